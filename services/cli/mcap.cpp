// echelon mcap recover FILE: a recording cut off by a killed recorder made a complete, indexed
// MCAP file again (a restarted recorder does this itself; this is for one that was not).
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "commands.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/mcap.hpp"

namespace echelon::cli {

void add_mcap(CLI::App& app) {
  auto* mcap = app.add_subcommand("mcap", "MCAP recordings (echelon record --mcap)");
  mcap->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto* recover = mcap->add_subcommand(
      "recover",
      "make a recording cut off mid-write (a killed recorder) complete and indexed: "
      "keeps every whole chunk, drops the torn end");
  recover->add_option("file", *file, "the .mcap file (rewritten in place)")
      ->required()
      ->check(CLI::ExistingFile);
  recover->callback([file] {
    const auto r = mcap::recover(*file);
    if (r.was_complete)
      log::info("{}: already complete, left as it is", *file);
    else
      log::info("{}: {} messages in {} chunks kept ({} bytes), {} torn bytes dropped", *file,
                r.messages, r.chunks, r.kept_bytes, r.dropped_bytes);
  });
}

}  // namespace echelon::cli
