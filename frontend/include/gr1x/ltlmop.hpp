// LTLMoP missions: .spec files (Structured English or LTL) with their .regions maps.
// Language: docs/structured-english.md. The two-step API (parse a Mission
// once, translate it for any group contents) is in gr1x/structured_english.hpp;
// this header keeps the one-call entry point used by load_spec_file().
#pragma once

#include <map>
#include <string>
#include <vector>

#include "gr1x/spec.hpp"

namespace gr1x {

// Group contents that override or extend those the mission declares
// (`gr1x compile --group G=a,b`), and direct correspondences
// (`--correspond G:a=x`).
struct GroupOverrides {
  std::map<std::string, std::vector<std::string>> groups;
  // group name → (member → partner)
  std::map<std::string, std::map<std::string, std::string>> correspondences;
};

// Loads a .spec and its region file and translates it into the IR (one-hot
// regions), with the overrides applied to the declared groups. Throws
// gr1x::Error: Input for a bad spec or region file (file:line:column), Usage
// for an override naming an unknown group.
Spec load_ltlmop_spec(const std::string& path, const GroupOverrides& groups = {});

}  // namespace gr1x
