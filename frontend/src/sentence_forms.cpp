// The table of sentence forms, and the dispatch that gives each sentence
// its form. The forms' functions are in forms_*.cpp, one file per family.
#include "sentence_forms.hpp"

#include <algorithm>

#include "sentence_parser.hpp"

namespace gr1x {

const std::vector<SentenceForm>& sentence_forms() {
  using F = SentenceForm;
  static const std::vector<SentenceForm> forms = {
      // pattern                             declaration conflicts first words
      F{"Group … is …",                      true,  false, {"group"},
        match_group, parse_group, nullptr, nullptr},
      F{"… correspond to …",                 true,  false, {},
        match_correspondence, parse_correspondence, nullptr, nullptr},
      F{"Environment starts with …",         false, false, {"environment", "env"},
        match_env_init, parse_env_init, nullptr, translate_env_init},
      F{"Robot starts [in …] [with …]",      false, false, {"robot", "you", "the"},
        match_robot_init, parse_robot_init, nullptr, translate_robot_init},
      F{"… is set on … and reset on …",      false, false, {},
        match_set_reset, parse_set_reset, nullptr, translate_set_reset},
      F{"… is toggled on …",                 false, false, {},
        match_toggle, parse_toggle, nullptr, translate_toggle},
      F{"After each time …, visit …",        false, false, {"after"},
        match_after_each, parse_after_each, declare_memory, translate_after_each},
      F{"Visit … at least once",             false, false, {},
        match_at_least_once, parse_at_least_once, declare_memory, translate_at_least_once},
      F{"If … then …",                       false, true,  {"if"},
        match_if_then, parse_if_then, nullptr, translate_if_then},
      F{"… if and only if …",                false, true,  {},
        match_iff, parse_iff, nullptr, translate_iff},
      F{"… unless …",                        false, true,  {},
        match_unless, parse_unless, nullptr, translate_unless},
      // A requirement on its own: `Visit R`, `Do a`, `Always not R`, … It
      // starts with a requirement's word, a condition's, a proposition or
      // the robot (`you are not in r1` is a requirement too).
      F{"Visit … / Do … / Always … (a requirement)", false, false,
        {"visit", "go", "do", "always", "infinitely", "stay", "add", "remove", "resynthesize",
         "not", "(", "any", "all", "each", "true", "false", "start", "end"},
        match_requirement, parse_requirement_sentence, nullptr, translate_requirement},
      // Pure LTL (parse_ltl): never recognized from Structured English.
      F{"LTL conjunct", false, false, {}, nullptr, nullptr, nullptr, translate_ltl},
      F{"FOLLOW_SENSOR_CONSTRAINTS", false, false, {}, nullptr, nullptr, nullptr, translate_follow_target},
  };
  return forms;
}

namespace {
const SentenceForm& form_translated_by(void (*translate)(Translator&, const Sentence&, const Binding&)) {
  for (const auto& f : sentence_forms())
    if (f.translate == translate) return f;
  throw Error(ErrorKind::Internal, "a sentence form is missing from the table");
}
}  // namespace

const SentenceForm& ltl_conjunct_form() {
  static const SentenceForm& form = form_translated_by(translate_ltl);
  return form;
}
const SentenceForm& follow_target_form() {
  static const SentenceForm& form = form_translated_by(translate_follow_target);
  return form;
}

bool starts_with_first_word(const SentenceParser& p, const SentenceForm& form) {
  const auto& words = form.first_words;
  return std::find(words.begin(), words.end(), p.word(0)) != words.end();
}

const char* form_name(const Sentence& sentence) { return sentence.form ? sentence.form->pattern : "?"; }

void parse_sentence(SentenceParser& p, bool declaration_pass) {
  if (p.size() == 0) return;
  const auto& forms = sentence_forms();
  const SentenceForm* form = nullptr;
  for (const auto& f : forms)
    if (f.matches && f.matches(p, f)) {
      form = &f;
      break;
    }
  if (declaration_pass || (form && form->declaration)) {
    if (declaration_pass && form && form->declaration) form->parse(p, *form);
    return;
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    if ((p.word(i) == "between" || p.word(i) == "within" || p.word(i) == "near") && !p.mission().find_prop(p.token(i)))
      p.fail(i, "the geometric locative '" + p.token(i) + "' is not supported (it needs region geometry)");
  if (!form) {
    std::string known;
    for (const auto& f : forms)
      if (f.matches) known += std::string(known.empty() ? "" : ", ") + "'" + f.pattern + "'";
    p.fail(0, "the sentence matches no form (expected one of " + known + ")");
  }
  if (form->conflicts) {
    for (const auto& other : forms)
      if (&other != form && other.conflicts && other.matches(p, other))
        p.fail(0, std::string("the sentence matches two forms, '") + form->pattern + "' and '" + other.pattern +
                      "'; split it into two sentences");
  }
  form->parse(p, *form);
}

}  // namespace gr1x
