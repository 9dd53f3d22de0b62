// The reader of one Structured English sentence: its words, the names they
// resolve to, and the two sub-languages every sentence form is built from —
// conditions (expressions, sentence_conditions.cpp) and requirements
// (sentence_requirements.cpp). Which form a sentence has, and what each form
// does with its words, is sentence_forms.cpp's table.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "gr1x/structured_english.hpp"

namespace gr1x {

struct Token {
  std::string text;
  int column;  // 1-based in the source line
};

// Splits a line into words (letters, digits, `_`), parentheses and commas;
// a final full stop is dropped. Any other character is an Input error that
// names it (a whole UTF-8 character, or the byte as \xHH).
std::vector<Token> tokenize(const std::string& line, const SourceLocation& where);

class SentenceParser {
 public:
  SentenceParser(Mission& mission, std::string text, SourceLocation where, std::vector<Token> tokens);

  // ---------------------------------------------------------- the words
  std::size_t size() const { return w_.size(); }
  // Word i in lower case, "" past the end.
  const std::string& word(std::size_t i) const;
  // Word i as written.
  const std::string& token(std::size_t i) const { return tok_[i].text; }
  // Whether the words from i on are `seq`.
  bool at(std::size_t i, std::initializer_list<const char*> seq) const;
  // First index in [b, e) where `seq` starts at paren depth 0, or npos.
  std::size_t find(std::size_t b, std::size_t e, std::initializer_list<const char*> seq) const;
  // `you`, `robot` or `the robot` at i.
  bool is_subject(std::size_t i) const;
  SourceLocation loc(std::size_t i) const;
  // Input errors that quote the sentence: at word `at`, or at `where`.
  [[noreturn]] void fail(std::size_t at, const std::string& message) const;
  [[noreturn]] void fail_at(const SourceLocation& where, const std::string& message) const;
  const std::string& text() const { return text_; }

  Mission& mission() { return m_; }
  const Mission& mission() const { return m_; }
  // A sentence with this one's text and location.
  Sentence make(const SentenceForm& form) const;

  // ---------------------------------------------------------- names
  // `a, b and c` in [b, e).
  std::vector<std::string> name_list(std::size_t b, std::size_t e) const;
  // The proposition named at token i; `region`: a place is expected there.
  // `resynthesize` is declared as an action the first time it is used.
  const Proposition& prop_at(std::size_t i, bool region = false);
  const GroupDecl& group_at(std::size_t i);
  // Records how the sentences use a group whose kind is not known yet.
  void note_usage(const GroupDecl& group, PropKind usage);

  // ---------------------------------------------------------- conditions
  struct Ctx {
    bool next = false;     // tense of bare atoms
    bool operand = false;  // inside `you are sensing …`: stop before a new subject
    bool sensing = false;  // inside `sensing …`: group usage hint
    bool region = false;   // after `in`, `visit`, `go to`: a place is expected
  };
  // The condition or proposition formula in words [b, e); `then`, if
  // given, says what may follow it, for the message about a word that
  // cannot.
  Expr parse_expr(std::size_t b, std::size_t e, Ctx ctx, const char* then = nullptr);
  Expr parse_expr(std::size_t b, std::size_t e);  // present tense off, no hints

  // ---------------------------------------------------------- requirements
  // `visit R`, `do a`, `always …`, `stay there`, `add to [group] G`, … in
  // [b, e), split at `and` before the next requirement's first word.
  // Group actions are recorded in the mission as they are read.
  std::vector<Requirement> parse_requirements(std::size_t b, std::size_t e);

 private:
  // The parser, the Expr tree and the translation recurse on nesting
  // (parentheses, `not`, verb phrases): past this many levels a sentence is
  // refused instead of running out of stack. `and`/`or` chains are n-ary.
  static constexpr int kMaxNesting = 200;  // as the LTL parser's
  int nesting_ = 0;
  struct Nesting {
    SentenceParser& p;
    explicit Nesting(SentenceParser& parser);
    ~Nesting() { --p.nesting_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;
  };

  Expr parse_or(Ctx ctx);
  Expr parse_and(Ctx ctx);
  Expr parse_unary(Ctx ctx);
  Expr parse_primary(Ctx ctx);
  Expr parse_atom(Ctx ctx);
  bool parse_verb_phrase(Ctx& ctx, bool& negated);

  Requirement parse_requirement(std::size_t b, std::size_t e, const Requirement* previous);
  void record_group_action(const Requirement& r);

  Mission& m_;
  std::string text_;
  SourceLocation where_;
  std::vector<Token> tok_;
  std::vector<std::string> w_;
  std::size_t pos_ = 0, end_ = 0;  // the expression parser's window
};

}  // namespace gr1x
