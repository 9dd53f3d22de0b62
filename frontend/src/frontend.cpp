#include "gr1x/frontend.hpp"

namespace gr1x {

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

LoadedSpec load_spec_file(const std::string& path, const GroupOverrides& groups) {
  LoadedSpec out;
  if (ends_with(path, ".slugsin") || ends_with(path, ".slugs")) {
    out.spec = read_slugsin_file(path);
    out.format = SpecFormat::Slugsin;
    out.default_semantics = Semantics::Standard;
  } else if (ends_with(path, ".spec")) {
    out.spec = load_ltlmop_spec(path, groups);
    out.format = SpecFormat::Ltlmop;
    out.default_semantics = Semantics::Robotics;
  } else {
    throw Error(ErrorKind::Input,
                "cannot tell the format of '" + path + "': expected a .slugsin or .spec file");
  }
  return out;
}

}  // namespace gr1x
