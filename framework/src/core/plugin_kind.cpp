#include <sfx/plugin.hpp>

namespace sfx {

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::mapping:
      return "mapping";
    case PluginKind::measuring:
      return "measuring";
    case PluginKind::distance:
      return "distance";
    case PluginKind::descriptor:
      return "descriptor";
  }
  return "?";
}

}  // namespace sfx
