// STUB: being written (helper: slugsin + CLI).
#include "gr1x/slugsin.hpp"
namespace gr1x {
Spec parse_slugsin(const std::string&, const std::string& file) {
  throw Error(ErrorKind::Input, "slugsin reader not implemented yet", {file, 0, 0});
}
Spec read_slugsin_file(const std::string& path) { return parse_slugsin("", path); }
void write_slugsin(std::ostream&, const Spec&) {}
std::string to_slugsin(const Spec&) { return {}; }
}  // namespace gr1x
