// STUB: being written (helper: Structured English front end).
#include "gr1x/ltlmop.hpp"
namespace gr1x {
Spec load_ltlmop_spec(const std::string& path, const GroupOverrides&) {
  throw Error(ErrorKind::Input, "LTLMoP reader not implemented yet", {path, 0, 0});
}
}  // namespace gr1x
