// The MCAP writer and recovery. What the records mean is checked by an independent reader
// (tests/mcap/check_mcap.mjs, @mcap/core); these tests check what that reader cannot see:
// the CRC's check value, determinism, and that a file cut anywhere recovers to exactly the file
// a writer closed after the surviving chunks would have written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <unistd.h>

#include "echelon/common/error.hpp"
#include "echelon/common/mcap.hpp"

namespace {

namespace fs = std::filesystem;
using echelon::mcap::Writer;
using echelon::mcap::WriterOptions;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

std::uint64_t le(const std::string& s, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t{static_cast<unsigned char>(s[at + i])} << (8 * i);
  return v;
}

fs::path temp(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("echelon-mcap-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

// Messages 0..n-1 on two channels, 10 ms apart, small chunks so that there are several.
// Returns the file offsets where each chunk group ends (a writer closing there).
void write_run(const fs::path& p, int n, const WriterOptions& o) {
  Writer w(p.string(), o);
  const auto s = w.add_schema("echelon.Test", "jsonschema", R"({"type":"object"})");
  const auto a = w.add_channel(s, "/a", "json", {{"k", "v"}});
  const auto b = w.add_channel(s, "/b", "json");
  w.add_metadata("run", {{"seed", "7"}});
  for (int i = 0; i < n; ++i) {
    const std::uint64_t t = 10'000'000ULL * static_cast<std::uint64_t>(i);
    const std::string body = R"({"i":)" + std::to_string(i) + "}";
    w.write(i % 3 == 0 ? b : a, static_cast<std::uint32_t>(i), t, t, body);
  }
  w.close();
}

WriterOptions small_chunks() {
  WriterOptions o;
  o.chunk_bytes = 400;
  return o;
}

TEST(Mcap, Crc32HasTheStandardCheckValue) {
  EXPECT_EQ(echelon::mcap::crc32("123456789"), 0xCBF43926u);
  // Continued in two parts, the same.
  EXPECT_EQ(echelon::mcap::crc32("56789", echelon::mcap::crc32("1234")), 0xCBF43926u);
}

TEST(Mcap, FileIsFramedByMagicAndItsFooterPointsAtTheSummary) {
  const auto p = temp("framed.mcap");
  write_run(p, 100, small_chunks());
  const std::string f = slurp(p);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.size(), 2 * magic.size() + 29);
  EXPECT_EQ(f.substr(0, 8), magic);
  EXPECT_EQ(f.substr(f.size() - 8), magic);
  const std::size_t footer = f.size() - 8 - 29;
  EXPECT_EQ(static_cast<unsigned char>(f[footer]), 0x02);
  const std::uint64_t summary = le(f, footer + 9, 8);
  const std::uint64_t offsets = le(f, footer + 17, 8);
  ASSERT_LT(summary, offsets);
  ASSERT_LT(offsets, footer);
  EXPECT_EQ(static_cast<unsigned char>(f[summary]), 0x03);  // the schemas come first
  EXPECT_EQ(static_cast<unsigned char>(f[offsets]), 0x0E);
  // The data end comes just before the summary, with the data section's CRC.
  const std::size_t data_end = summary - 13;
  EXPECT_EQ(static_cast<unsigned char>(f[data_end]), 0x0F);
  EXPECT_EQ(le(f, data_end + 9, 4), echelon::mcap::crc32(std::string_view(f).substr(0, data_end)));
  // The footer's CRC covers the summary through the footer's offsets.
  EXPECT_EQ(le(f, footer + 25, 4),
            echelon::mcap::crc32(std::string_view(f).substr(summary, footer + 25 - summary)));
}

TEST(Mcap, SameWritesGiveTheSameBytes) {
  const auto p = temp("one.mcap"), q = temp("two.mcap");
  write_run(p, 250, small_chunks());
  write_run(q, 250, small_chunks());
  EXPECT_EQ(slurp(p), slurp(q));
}

TEST(Mcap, ChunksCloseOnSizeAndOnLogTimeSpan) {
  WriterOptions by_time;
  by_time.chunk_span_ns = 500'000'000;  // 0.5 s: 50 messages 10 ms apart
  const auto p = temp("span.mcap");
  {
    Writer w(p.string(), by_time);
    const auto c = w.add_channel(0, "/c", "json");
    for (int i = 0; i < 200; ++i) w.write(c, 0, 10'000'000ULL * i, 0, "{}");
    w.close();
    EXPECT_EQ(w.chunks(), 4u);
    EXPECT_EQ(w.messages(), 200u);
  }
  Writer w(temp("size.mcap").string(), small_chunks());
  const auto c = w.add_channel(0, "/c", "json");
  for (int i = 0; i < 200; ++i) w.write(c, 0, 0, 0, std::string(100, 'x'));
  w.close();
  EXPECT_GE(w.chunks(), 50u);  // 131 bytes a message against 400 a chunk
}

TEST(Mcap, WritingToAnUnknownChannelIsRefused) {
  Writer w(temp("unknown.mcap").string());
  EXPECT_THROW(w.write(1, 0, 0, 0, "{}"), std::invalid_argument);
}

TEST(Mcap, AnUnwritableFileIsAnInputErrorNamingIt) {
  try {
    Writer w("/nonexistent-dir/x.mcap");
    FAIL() << "no error";
  } catch (const echelon::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.mcap"), std::string::npos);
  }
}

// A file cut at any byte recovers to the file a writer closed after the chunks that survived
// whole (with their message indexes) would have written, byte for byte.
TEST(Mcap, AFileCutAnywhereRecoversToTheFileOfItsWholeChunks) {
  const auto full = temp("full.mcap");
  write_run(full, 120, small_chunks());
  const std::string f = slurp(full);
  // The message counts each prefix of whole chunks holds: written again with fewer messages.
  // Which messages reach a chunk depends only on the bytes, so a writer of the first m
  // messages that is closed produces a prefix of `f` up to its data end.
  std::map<std::uint64_t, std::string> by_kept;  // data-section length -> the expected file
  for (int m = 0; m <= 120; ++m) {
    const auto p = temp("prefix.mcap");
    write_run(p, m, small_chunks());
    const std::string g = slurp(p);
    const std::uint64_t summary = le(g, g.size() - 8 - 29 + 9, 8);
    const std::uint64_t data_end = summary - 13;
    // Only those whose whole data section is a prefix of the full file (no open chunk
    // flushed early at close).
    if (f.compare(0, data_end, g, 0, data_end) == 0) by_kept[data_end] = g;
  }
  ASSERT_GE(by_kept.size(), 10u);
  const std::uint64_t full_data_end = le(f, f.size() - 8 - 29 + 9, 8) - 13;
  for (std::uint64_t cut = by_kept.begin()->first; cut < full_data_end; cut += 37) {
    const auto p = temp("cut.mcap");
    spit(p, f.substr(0, cut));
    const auto r = echelon::mcap::recover(p.string());
    EXPECT_FALSE(r.was_complete);
    const auto it = by_kept.upper_bound(cut);
    ASSERT_NE(it, by_kept.begin()) << "cut " << cut;
    const auto& expected = std::prev(it)->second;
    EXPECT_EQ(r.kept_bytes, std::prev(it)->first) << "cut " << cut;
    EXPECT_EQ(slurp(p), expected) << "cut " << cut;
    // Recovered once, complete.
    EXPECT_TRUE(echelon::mcap::recover(p.string()).was_complete);
  }
}

TEST(Mcap, RecoveringSomethingElseIsAnInputError) {
  const auto p = temp("not.mcap");
  spit(p, "t,x,y\n0,1,2\n");
  EXPECT_THROW(echelon::mcap::recover(p.string()), echelon::InputError);
}

// A crash can leave a file's last blocks as zeros: they are no records (opcode 0), and the
// recovery is that of the file without them.
TEST(Mcap, ATailOfZerosIsNotTakenForRecords) {
  const auto full = temp("zeros-full.mcap");
  write_run(full, 60, small_chunks());
  const std::string f = slurp(full);
  const auto cut = temp("zeros-cut.mcap"), zeros = temp("zeros.mcap");
  spit(cut, f.substr(0, f.size() / 2));
  spit(zeros, f.substr(0, f.size() / 2) + std::string(4096, '\0'));
  const auto a = echelon::mcap::recover(cut.string());
  const auto b = echelon::mcap::recover(zeros.string());
  EXPECT_EQ(a.kept_bytes, b.kept_bytes);
  EXPECT_EQ(a.chunks, b.chunks);
  EXPECT_GT(b.chunks, 0u);
  EXPECT_EQ(slurp(cut), slurp(zeros));
}

TEST(Mcap, AFileWithoutAHeaderRecordIsRefused) {
  const auto full = temp("header-full.mcap");
  write_run(full, 10, small_chunks());
  std::string f = slurp(full);
  f = f.substr(0, f.size() - 20);  // cut: recover() would mend it
  f[8] = 0x03;                     // but the first record is a Schema, not a Header
  const auto p = temp("no-header.mcap");
  spit(p, f);
  EXPECT_THROW(echelon::mcap::recover(p.string()), echelon::InputError);
}

// A write error (a full disk) is thrown once; the file is closed then, and every later call
// writes nothing and throws nothing (the recorder's CSV goes on).
TEST(Mcap, AWriteErrorIsThrownOnceAndNothingMoreIsWritten) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const auto open_files = [] {
    return std::distance(fs::directory_iterator("/proc/self/fd"), fs::directory_iterator{});
  };
  const auto before = open_files();
  int thrown = 0;
  {
    WriterOptions o;
    o.chunk_bytes = 200;
    Writer w("/dev/full", o);
    const auto s = w.add_schema("echelon.Test", "jsonschema", R"({"type":"object"})");
    const auto c = w.add_channel(s, "/a", "json");
    for (int i = 0; i < 1000; ++i) {
      try {
        w.write(c, static_cast<std::uint32_t>(i), 1000ULL * i, 1000ULL * i, R"({"i":0})");
      } catch (const echelon::InputError& e) {
        ++thrown;
        EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
      }
    }
    EXPECT_TRUE(w.failed());
    EXPECT_NO_THROW(w.close_chunk());
    EXPECT_NO_THROW(w.close());
  }
  EXPECT_EQ(thrown, 1);
  EXPECT_EQ(open_files(), before);  // the file was closed
}

}  // namespace
