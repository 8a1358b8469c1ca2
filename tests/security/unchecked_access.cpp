// A Fast DDS whose access control does not check its own participant: preloaded into the rogue
// robot (LD_PRELOAD), it replaces the builtin plugin's checks of a local writer and reader, so
// that the rogue gets writers and readers its permissions do not grant, as a patched library
// would. What such a participant announces is unchanged (the same governance, the same
// permissions), so the fleet's own participants decide alone: the test checks that they refuse
// it (docs/security.md, hole 4).
//
// The two functions are exported by libfastrtps, and the plugin's vtable refers to them by
// symbol, so a preloaded definition takes their place. This declares just enough of the class to
// define them under their names.
#include <cstdint>
#include <string>
#include <vector>

namespace eprosima::fastrtps::rtps::security {

class Handle;
class SecurityException;

class Permissions {
 public:
  bool check_create_datawriter(const Handle&, std::uint32_t, const std::string&,
                               const std::vector<std::string>&, SecurityException&);
  bool check_create_datareader(const Handle&, std::uint32_t, const std::string&,
                               const std::vector<std::string>&, SecurityException&);
};

bool Permissions::check_create_datawriter(const Handle&, std::uint32_t, const std::string&,
                                          const std::vector<std::string>&, SecurityException&) {
  return true;
}

bool Permissions::check_create_datareader(const Handle&, std::uint32_t, const std::string&,
                                          const std::vector<std::string>&, SecurityException&) {
  return true;
}

}  // namespace eprosima::fastrtps::rtps::security
