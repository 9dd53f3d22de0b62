// gr1x compile: an LTLMoP mission → GR(1) formulas (printed) or slugsin.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gr1x/atomic_file.hpp"
#include "gr1x/error.hpp"
#include "gr1x/slugsin.hpp"
#include "gr1x/structured_english.hpp"

namespace gr1x::cli {

const char* const kCompileHelp =
    "usage: gr1x compile FILE.spec [--group G=a,b ...] [--correspond G:a=x ...]\n"
    "                    [-o OUT.slugsin] [--region-encoding onehot|bits]\n"
    "\n"
    "Translates an LTLMoP mission (Structured English with groups, or LTL) and\n"
    "its .regions map into GR(1). Without -o, prints the formulas of each part\n"
    "(env init, sys init, env safety, sys safety, env liveness, sys liveness),\n"
    "each under the sentence it came from, as file:line:column and text.\n"
    "\n"
    "  --group G=a,b        set the members of group G (open world: its contents\n"
    "                       now); `--group G=` empties it. Repeatable.\n"
    "  --correspond G:a=x   pair member a of G (added if absent) with x in the\n"
    "                       group G corresponds to. Repeatable.\n"
    "  -o OUT.slugsin       write slugsin instead of printing\n"
    "  --region-encoding E  onehot (default: one output per region, named as the\n"
    "                       region) or bits (LTLMoP's bit0..bitN, bit0 most\n"
    "                       significant)\n"
    "\n"
    "Exit codes: 0 success, 2 bad spec or command line.\n";

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep))
    if (!part.empty()) out.push_back(part);
  return out;
}

void print_part(std::ostream& out, const Spec& spec, const char* title, const char* wrap_open,
                const std::vector<FormulaId>& formulas, const std::vector<Origin>& origins) {
  out << "\n== " << title << " (" << formulas.size() << ") ==\n";
  if (formulas.empty()) out << "  true\n";
  const Origin* last = nullptr;
  for (std::size_t i = 0; i < formulas.size(); ++i) {
    const Origin* o = i < origins.size() ? &origins[i] : nullptr;
    if (o && (!last || o->where.str() != last->where.str() || o->text != last->text)) {
      out << "  # " << o->where.str() << ": " << o->text << "\n";
      last = o;
    }
    out << "    " << wrap_open << to_infix(spec, formulas[i]) << (*wrap_open ? ")" : "") << "\n";
  }
}

const OptionSpec kCompileOptions[] = {
    {"--group", OptionSpec::Value::Required},
    {"--correspond", OptionSpec::Value::Required},
    {"-o", OptionSpec::Value::Required},
    {"--output", OptionSpec::Value::Required},
    {"--region-encoding", OptionSpec::Value::Required},
};

}  // namespace

int cmd_compile(const Args& args) {
  const ParsedArgs parsed = parse_args("compile", args, kCompileOptions);
  if (parsed.positional.empty()) throw Error(ErrorKind::Usage, "compile needs a .spec file (see gr1x compile --help)");
  if (parsed.positional.size() > 1)
    throw Error(ErrorKind::Usage, "compile takes one spec file (got '" + parsed.positional[0] + "' and '" +
                                      parsed.positional[1] + "')");
  const std::string& file = parsed.positional[0];
  std::string output;
  GroupOverrides overrides;
  TranslateOptions options;
  // In command-line order: a later --group G=... replaces an earlier one.
  for (const ParsedOption& o : parsed.options) {
    const std::string& v = *o.value;
    if (o.name == "--group") {
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0)
        throw Error(ErrorKind::Usage, "--group expects G=a,b (got '" + v + "')");
      overrides.groups[v.substr(0, eq)] = split(v.substr(eq + 1), ',');
    } else if (o.name == "--correspond") {
      const auto colon = v.find(':'), eq = v.find('=');
      if (colon == std::string::npos || eq == std::string::npos || colon == 0 || eq < colon + 2 ||
          eq + 1 >= v.size())
        throw Error(ErrorKind::Usage, "--correspond expects G:a=x (got '" + v + "')");
      overrides.correspondences[v.substr(0, colon)][v.substr(colon + 1, eq - colon - 1)] = v.substr(eq + 1);
    } else if (o.name == "-o" || o.name == "--output") {
      output = v;
    } else if (o.name == "--region-encoding") {
      if (v == "onehot") options.region_encoding = RegionEncoding::OneHot;
      else if (v == "bits") options.region_encoding = RegionEncoding::Bits;
      else throw Error(ErrorKind::Usage, "--region-encoding expects onehot or bits (got '" + v + "')");
    }
  }

  const Mission mission = load_mission(file);
  const GroupContents groups = apply_overrides(mission, overrides);
  const Spec spec = translate(mission, groups, options);
  for (const auto& note : mission.regions.notes) std::fprintf(stderr, "gr1x compile: note: %s\n", note.c_str());

  if (!output.empty()) {
    write_file_atomically(output, [&](std::ostream& out) { write_slugsin(out, spec); });
    std::fprintf(stderr, "gr1x compile: wrote %s (%zu inputs, %zu outputs)\n", output.c_str(),
                 spec.num_inputs(), spec.num_outputs());
    return 0;
  }
  std::ostringstream out;
  out << "# " << file << "\n";
  auto names = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? std::string("(none)") : s;
  };
  out << "inputs:  " << names(spec.inputs) << "\n";
  out << "outputs: " << names(spec.outputs) << "\n";
  for (const auto& g : mission.groups) out << "group " << g.name << " = {" << names(groups.of(g.name)) << "}\n";
  for (SpecPart part : kSpecParts) {
    const char* wrap = part == SpecPart::EnvInit || part == SpecPart::SysInit ? "" : is_liveness(part) ? "[]<>(" : "[](";
    print_part(out, spec, to_string(part), wrap, spec.part(part), spec.origins(part));
  }
  std::fputs(out.str().c_str(), stdout);
  return 0;
}

}  // namespace gr1x::cli
