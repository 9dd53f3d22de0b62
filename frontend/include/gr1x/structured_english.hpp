// Structured English with open-world abstractions (and LTLMoP's pure LTL)
// translated to the GR(1) IR. Language: docs/structured-english.md.
//
// Two steps, so that the executor and local re-solving can re-translate
// cheaply whenever groups grow, without touching any file:
//
//   Mission m = load_mission("mission.spec");        // parse once
//   GroupContents g = m.initial_groups();             // as the spec declares
//   g.add_to_group("Letters", "l1");                  // the open world grows
//   g.add_to_group("Offices", "r1");
//   Spec spec = translate(m, g);                      // cheap, repeatable
//
// The model that sits between the two steps (Mission, Sentence,
// GroupContents, …) is in gr1x/mission.hpp.
//
// Every formula of the Spec carries its Origin (sentence text and
// file:line:column) in the *_origin vectors; region constraints carry the
// region file as origin.
//
// Region encoding: one output per region, named as the region, with "exactly
// one region" in sys init and sys safety and adjacency (symmetric, staying
// allowed) over next values; with no start region every region is allowed
// initially. RegionEncoding::Bits gives LTLMoP's encoding instead (outputs
// bit0..bitN-1, bit0 most significant, region k = binary code of k in map
// order) for slugsin export.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gr1x/error.hpp"
#include "gr1x/ltlmop.hpp"
#include "gr1x/mission.hpp"
#include "gr1x/regions.hpp"
#include "gr1x/spec.hpp"

namespace gr1x {

// ---------------------------------------------------------------- parsing

// A sensor, action or custom proposition as a .spec's SETTINGS declare it.
struct DeclaredProp {
  std::string name;
  bool enabled = true;  // `name, 1` (customs are always enabled)
  int line = 0;         // in the .spec (0: not from a file)
  int column = 0;
  bool operator==(const DeclaredProp&) const = default;
};

// Everything a .spec says besides the sentences (its SETTINGS section).
struct SpecSettings {
  std::vector<DeclaredProp> sensors, actions, customs;
  std::string region_file;  // as written (relative to the .spec)
  int region_file_line = 0;
  std::map<std::string, std::string> compile_options;
  std::map<std::string, std::vector<std::string>> region_mapping;
  std::vector<std::string> spec_lines;  // the Spec text, one entry per line
  int spec_first_line = 0;              // file line of spec_lines[0]
};

// Parses the sections of a .spec file (no sentence parsing).
SpecSettings parse_spec_settings(const std::string& text, const std::string& file);

// Parses the Structured English (or, with settings.compile_options parser:
// ltl, the LTL) of a mission. `regions` supplies the region names. Throws
// gr1x::Error (Input) at file:line:column, quoting the sentence; also for a
// proposition whose name is not a proposition name (see
// proposition_name_error) or that is declared twice.
Mission parse_mission(const SpecSettings& settings, const RegionMap& regions,
                      const std::string& file);

// Parses pure LTL (LTLMoP `parser: ltl`): GR(1) conjuncts `φ` (init),
// `[](φ)` (safety, `next(p)` for next values) and `[]<>(φ)` (liveness) with
// `!`, `&`, `|`, `->`, `<->`, over the mission's propositions (LTLMoP's `e.`
// and `s.` prefixes allowed); one Sentence per top-level conjunct. Conjuncts
// are joined by `&` or written one per line, as LTLMoP writes them. A line of
// dashes (`--`) separates the assumptions above from the guarantees below;
// without it, the propositions a conjunct names decide its side. LTLMoP's
// macros: STAY_THERE (the region does not change), TARGET_IS_STATIONARY
// (the target's region sensors sbit0… do not change) and, as a conjunct of
// its own, FOLLOW_SENSOR_CONSTRAINTS (the target moves along the map:
// sensors sbit0…, bit0 most significant, code k = region k in map order,
// declared as sensors when the spec has not). `text` starts at file line
// `first_line`.
std::vector<Sentence> parse_ltl(const std::string& text, int first_line, Mission& mission);

// Reads a .spec and its region file (RegionFile, relative to the .spec).
// Both must be regular files of at most 256 MiB.
Mission load_mission(const std::string& spec_path);
// load_mission on texts instead of files (for the fuzzers): `regions_text`
// stands for the file the spec's RegionFile names, read as `region_path`;
// it is not parsed when the spec names no region file.
Mission parse_mission_texts(const std::string& spec_text, const std::string& spec_path,
                            const std::string& regions_text, const std::string& region_path);

// Convenience for tests and tools: a mission from Structured English text
// with the given propositions and region map (no files involved).
Mission mission_from_text(const std::string& spec_text, const std::vector<std::string>& sensors,
                          const std::vector<std::string>& actions,
                          const std::vector<std::string>& customs, const RegionMap& regions,
                          const std::string& file = "<spec>");

// ---------------------------------------------------------------- translation

enum class RegionEncoding { OneHot, Bits };

struct TranslateOptions {
  RegionEncoding region_encoding = RegionEncoding::OneHot;
};

// Translates the mission with the given group contents. Group members that
// name no proposition become new sensors (groups of sensor kind) or new
// actions. Throws gr1x::Error (Input) for a group mixing kinds, a member
// whose name is not a proposition name, correspondences between groups of
// different sizes, a missing partner.
Spec translate(const Mission& mission, const GroupContents& groups,
               const TranslateOptions& options = {});

// Applies `--group` / `--correspond` overrides to the mission's groups.
// Throws gr1x::Error (Usage) for an unknown group, and at the group's
// declaration for a correspondence to a group that corresponds to none.
GroupContents apply_overrides(const Mission& mission, const GroupOverrides& overrides);

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace gr1x
