// Structured English with open-world abstractions (and LTLMoP's pure LTL)
// translated to the GR(1) IR. Language: ../docs/structured-english.md.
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
#include "gr1x/spec.hpp"

namespace gr1x {

enum class PropKind { Sensor, Action, Custom, Region };
const char* to_string(PropKind kind);
std::string with_article(PropKind kind);  // "a sensor", "an action", …

// ---------------------------------------------------------------- regions

// The places of a .regions file: `boundary` and Obstacles removed.
struct RegionMap {
  std::string file;
  std::vector<std::string> regions;  // in file order
  // Adjacent pairs (i < j), from Transitions; staying is always allowed.
  std::vector<std::pair<std::size_t, std::size_t>> adjacent;
  std::vector<std::string> notes;  // approximations made (printed by compile)

  std::ptrdiff_t find(const std::string& name) const;  // exact name, or -1
  bool are_adjacent(std::size_t a, std::size_t b) const;
};

// Reads both region formats (one tab-separated line per region, or a JSON
// list of objects with "name"), Obstacles and Transitions. Throws
// gr1x::Error (Input) for an unreadable or malformed file.
RegionMap parse_regions(const std::string& text, const std::string& file);
RegionMap read_regions_file(const std::string& path);

// ---------------------------------------------------------------- the mission AST

// A condition or requirement expression. Atoms carry their tense: `next`
// means the present tense of the sentence (the next step); liveness
// translation drops it.
struct Expr {
  enum class Kind {
    True, False,
    Prop,           // name = declared spelling
    Not, And, Or, Implies, Iff,
    Any, All, Each,  // name = group (declared spelling)
    Corresponding,   // `the corresponding G`, name = G
    StartOf, EndOf,  // args[0] is a Prop
  };
  Kind kind = Kind::True;
  bool next = false;
  std::string name;
  std::vector<Expr> args;
  SourceLocation where;
};

// One requirement of a sentence (`visit R`, `do a`, `stay there`, …).
struct Requirement {
  enum class Kind {
    Safety,           // [](… -> body) over next values
    Liveness,         // []<>(… -> body), next dropped
    Stay,             // the region does not change
    StayAtGoal,       // `go to φ and stay there`: [](… -> (φ -> stay))
    AddToGroup,       // the action `_add_to_<group>`
    RemoveFromGroup,  // the action `_remove_from_<group>`
  };
  Kind kind = Kind::Safety;
  Expr body;          // Safety, Liveness, StayAtGoal
  std::string group;  // Add/RemoveFromGroup: declared group name
  bool split_all = false;  // Liveness `visit all G`: one goal per member
};

struct Sentence {
  enum class Kind {
    EnvInit,     // body; init_with
    SysInit,     // body (may be True), start region in `region`; init_with
    Rule,        // [if condition then | unless | iff] requirements
    SetReset,    // prop is set on condition and reset on reset
    Toggle,      // prop is toggled on condition
    AfterEach,   // after each time condition, visit body (memory prop `prop`)
    AtLeastOnce, // visit body at least once (memory prop `prop`)
    Ltl,         // pure LTL conjunct: body in part `ltl_part`
  };
  enum class Link { None, If, Unless, Iff };
  enum class InitWith { Formula, False, True };
  enum class LtlPart { Init, Safety, Liveness };

  Kind kind = Kind::Rule;
  SourceLocation where;
  std::string text;  // the sentence as written

  Link link = Link::None;
  Expr condition;
  std::vector<Requirement> requirements;
  Expr body;
  Expr reset;
  std::string prop;    // SetReset/Toggle/memory: the robot proposition
  std::string region;  // SysInit: start region, or empty
  InitWith init_with = InitWith::Formula;
  LtlPart ltl_part = LtlPart::Init;
};

struct Proposition {
  std::string name;  // declared spelling
  PropKind kind;
};

struct GroupDecl {
  std::string name;  // declared spelling
  std::vector<std::string> members;
  SourceLocation where;
  std::string text;
  // Kind the sentences imply for members that name no proposition yet
  // (`you are sensing any G` → Sensor); Action when nothing says otherwise.
  PropKind usage = PropKind::Action;
  bool usage_known = false;
};

// `G correspond to H` (groups, by position) or `a, b correspond to x, y`.
struct CorrespondenceDecl {
  std::string from, to;  // group names; empty for proposition pairs
  std::vector<std::pair<std::string, std::string>> pairs;  // proposition pairs
  SourceLocation where;
  std::string text;
};

// The open-world actions a mission uses, for the executor.
struct GroupAction {
  std::string output;  // e.g. `_add_to_letters`
  std::string group;   // declared group name
  bool add = true;     // false: remove from group
};

// Group contents at one moment. Keys are declared group names; members keep
// their order, which is what positional correspondence pairs.
struct GroupContents {
  std::map<std::string, std::vector<std::string>> members;
  // Group correspondences (from, to), copied from the mission so that the
  // helpers below can keep corresponding groups aligned.
  std::vector<std::pair<std::string, std::string>> correspondences;

  const std::vector<std::string>& of(const std::string& group) const;
  // Appends `member` (no-op if already present).
  void add_to_group(const std::string& group, const std::string& member);
  // Removes `member` and, from each group G corresponds to, the member at
  // the same position. Returns false when `member` was not in the group.
  bool remove_from_group(const std::string& group, const std::string& member);
  // Makes `partner` the partner of `member` (added to `group` if absent) in
  // `partner_group`, by position. Throws gr1x::Error (Usage) when the
  // earlier members of `group` have no partners yet.
  void set_partner(const std::string& group, const std::string& member,
                   const std::string& partner_group, const std::string& partner);
};

// The default name of a new member of `group` (paper's naming scheme
// `<group singular><n>`, lower case: `letter1`, `letter2`, …), the first
// that no group of `contents` holds yet.
std::string default_member_name(const std::string& group, const GroupContents& contents);

struct Mission {
  std::string name;  // the file name
  std::string file;  // the path, for messages
  std::vector<Proposition> propositions;  // enabled sensors, actions, customs, regions
  std::vector<std::string> disabled;      // disabled sensors and actions
  RegionMap regions;
  bool ltl = false;  // `parser: ltl`
  std::vector<GroupDecl> groups;
  std::vector<CorrespondenceDecl> correspondences;
  std::vector<Sentence> sentences;
  std::vector<GroupAction> group_actions;
  // Fresh memory propositions of `after each time` / `at least once`.
  std::vector<std::string> memory_props;

  GroupContents initial_groups() const;
  // Declared spelling of a group, matched case-insensitively and with
  // plural/singular forms (`Letter` finds `Letters`); nullptr if none.
  const GroupDecl* find_group(const std::string& name) const;
  // Declared proposition, case-insensitively; nullptr if none.
  const Proposition* find_prop(const std::string& name) const;
};

// Everything a .spec says besides the sentences (its SETTINGS section).
struct SpecSettings {
  std::vector<std::pair<std::string, bool>> sensors, actions;  // name, enabled
  std::vector<std::string> customs;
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
// gr1x::Error (Input) at file:line:column, quoting the sentence.
Mission parse_mission(const SpecSettings& settings, const RegionMap& regions,
                      const std::string& file);

// Parses pure LTL (LTLMoP `parser: ltl`): a conjunction of GR(1) formulas
// `φ` (init), `[](φ)` (safety, `next(p)` for next values) and `[]<>(φ)`
// (liveness) with `!`, `&`, `|`, `->`, `<->`, over the mission's
// propositions; one Sentence (Kind::Ltl) per top-level conjunct. `text`
// starts at file line `first_line`.
std::vector<Sentence> parse_ltl(const std::string& text, int first_line, Mission& mission);

// Reads a .spec and its region file (RegionFile, relative to the .spec).
Mission load_mission(const std::string& spec_path);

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
// actions. Throws gr1x::Error (Input) for a group mixing kinds,
// correspondences between groups of different sizes, a missing partner.
Spec translate(const Mission& mission, const GroupContents& groups,
               const TranslateOptions& options = {});

// Applies `--group` / `--correspond` overrides to the mission's groups.
// Throws gr1x::Error (Usage) for an unknown group.
GroupContents apply_overrides(const Mission& mission, const GroupOverrides& overrides);

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace gr1x
