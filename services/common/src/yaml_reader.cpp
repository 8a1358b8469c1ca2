#include "yaml_reader.hpp"

#include <filesystem>
#include <map>

namespace echelon::yaml {

namespace fs = std::filesystem;

void find_duplicate_keys(const YAML::Node& n, const std::string& prefix, Reader& r) {
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      find_duplicate_keys(n[i], prefix + "[" + std::to_string(i) + "]", r);
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : n) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("(not a scalar)");
    const auto [at, fresh] = first_line.emplace(key, kv.first.Mark().line + 1);
    if (!fresh)
      r.problem(kv.first, Reader::join(prefix, key),
                "given twice (first on line " + std::to_string(at->second) + ")");
    find_duplicate_keys(kv.second, Reader::join(prefix, key), r);
  }
}

YAML::Node load_yaml(const std::string& path) {
  // Not a device, a pipe or a folder (/dev/zero would be read for ever), nor a file far larger
  // than any scenario.
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
    throw InputError(path + ": not a regular file");
  if (fs::exists(path, ec) && fs::file_size(path, ec) > kMaxBytes)
    throw InputError(path + ": larger than 16 MB: not a scenario or configuration file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open file");
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
  if (root.IsNull()) throw InputError(path + ": the file is empty");
  if (!root.IsMap())
    throw InputError(path +
                     ": not a YAML mapping of keys (key: value lines); is it the right file?");
  Reader r(path);
  find_duplicate_keys(root, "", r);
  r.throw_if_any();
  return root;
}

}  // namespace echelon::yaml
