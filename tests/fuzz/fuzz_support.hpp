// Shared by the fuzz targets: the input as a file where the loaders want a path, and a reader
// that turns the input's bytes into the values a target needs (the same bytes, the same
// values: a crash found is a file that replays it).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace echelon::fuzz {

// A folder of this process's own under the system's temp folder, holding `config` (a link to
// the project's config/) so that a scenario's relative paths (../config/...) resolve as they
// do from scenarios/.
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    auto d =
        std::filesystem::temp_directory_path() / ("echelon-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d / "scenarios");
    std::error_code ignored;
    std::filesystem::create_directory_symlink(ECHELON_SOURCE_DIR "/config", d / "config", ignored);
    return d;
  }();
  return dir;
}

// Writes the input to work_dir()/name and returns the path.
inline std::string as_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const auto path = work_dir() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path.string();
}

// Reads values off the front of the input; zeros once it is used up.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return size_ == 0; }
  std::uint8_t byte() { return take<std::uint8_t>(); }
  std::uint32_t u32() { return take<std::uint32_t>(); }
  // Any double, NaN and infinities included, or one of the values a careless sender makes.
  double real() {
    switch (byte() % 4) {
      case 0:
        return take<double>();
      case 1:
        return static_cast<double>(static_cast<std::int16_t>(take<std::uint16_t>())) / 16.0;
      case 2:
        return static_cast<double>(byte()) / 10.0;
      default:
        return -1.0;
    }
  }
  std::string text(std::size_t max) {
    const std::size_t n = std::min<std::size_t>(byte() % (max + 1), size_);
    std::string s(reinterpret_cast<const char*>(data_), n);
    data_ += n;
    size_ -= n;
    return s;
  }

 private:
  template <typename T>
  T take() {
    T v{};
    const std::size_t n = std::min(sizeof(T), size_);
    std::memcpy(&v, data_, n);
    data_ += n;
    size_ -= n;
    return v;
  }
  const std::uint8_t* data_;
  std::size_t size_;
};

// A property the target checks; breaking it is a finding, like a crash.
#define ECHELON_FUZZ_REQUIRE(cond)                                                           \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "fuzz property broken: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)

}  // namespace echelon::fuzz
