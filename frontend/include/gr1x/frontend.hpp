// gr1x front ends: reading specifications into the IR (gr1x/spec.hpp).
//
// load_spec_file() picks the reader by file extension:
//   .slugsin / .slugs   slugsin                 (default semantics: standard)
//   .spec               LTLMoP Structured English or LTL, with its .regions
//                                               (default semantics: robotics)
#pragma once

#include <string>

#include "gr1x/ltlmop.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/semantics.hpp"
#include "gr1x/spec.hpp"

namespace gr1x {

enum class SpecFormat { Slugsin, Ltlmop };

struct LoadedSpec {
  Spec spec;
  SpecFormat format = SpecFormat::Slugsin;
  Semantics default_semantics = Semantics::Standard;
};

// Throws gr1x::Error (Input) for an unknown extension, an unreadable file or
// a malformed spec.
LoadedSpec load_spec_file(const std::string& path, const GroupOverrides& groups = {});

}  // namespace gr1x
