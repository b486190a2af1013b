// Tokenizer and parser of knowledge files (the Prolog fact subset documented in knowledge.hpp).
#include <cctype>
#include <map>
#include <tuple>

#include "facet/core/error.hpp"
#include "facet/semantic/knowledge.hpp"
#include "knowledge_detail.hpp"

namespace facet::semantic::detail {

namespace {

enum class Tok : std::uint8_t { kAtom, kVariable, kOpen, kClose, kComma, kDot, kNot, kNeck, kEnd };

struct Token {
  Tok kind = Tok::kEnd;
  std::string text;
  std::size_t line = 1;
};

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  Token Next() {
    SkipSpaceAndComments();
    Token t;
    t.line = line_;
    if (pos_ >= text_.size()) return t;
    const char c = text_[pos_];
    const auto is_word = [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; };
    if (std::islower(static_cast<unsigned char>(c)) || std::isupper(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = pos_;
      while (pos_ < text_.size() && is_word(text_[pos_])) ++pos_;
      t.text = std::string(text_.substr(start, pos_ - start));
      t.kind = std::islower(static_cast<unsigned char>(c)) ? Tok::kAtom : Tok::kVariable;
      return t;
    }
    ++pos_;
    switch (c) {
      case '(': t.kind = Tok::kOpen; return t;
      case ')': t.kind = Tok::kClose; return t;
      case ',': t.kind = Tok::kComma; return t;
      case '.': t.kind = Tok::kDot; return t;
      case '\\':
        if (pos_ < text_.size() && text_[pos_] == '+') {
          ++pos_;
          t.kind = Tok::kNot;
          return t;
        }
        break;
      case ':':
        if (pos_ < text_.size() && text_[pos_] == '-') {
          ++pos_;
          t.kind = Tok::kNeck;
          return t;
        }
        break;
      default: break;
    }
    const std::string shown = std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c) : "\\x" + Hex(c);
    throw FormatError::AtLine(source_, line_, "unexpected character '" + shown + "'");
  }

 private:
  static std::string Hex(char c) {
    static const char* digits = "0123456789abcdef";
    const auto u = static_cast<unsigned char>(c);
    return {digits[u >> 4], digits[u & 15]};
  }

  void SkipSpaceAndComments() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (c == '%') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
        const std::size_t open_line = line_;
        pos_ += 2;
        while (pos_ + 1 < text_.size() && !(text_[pos_] == '*' && text_[pos_ + 1] == '/')) {
          if (text_[pos_] == '\n') ++line_;
          ++pos_;
        }
        if (pos_ + 1 >= text_.size()) throw FormatError::AtLine(source_, open_line, "unterminated /* comment");
        pos_ += 2;
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

std::string Describe(const Token& t) {
  switch (t.kind) {
    case Tok::kAtom: return "'" + t.text + "'";
    case Tok::kVariable: return "variable '" + t.text + "'";
    case Tok::kOpen: return "'('";
    case Tok::kClose: return "')'";
    case Tok::kComma: return "','";
    case Tok::kDot: return "'.'";
    case Tok::kNot: return "'\\+'";
    case Tok::kNeck: return "':-'";
    case Tok::kEnd: return "end of file";
  }
  return "?";
}

}  // namespace

std::vector<Clause> ParseClauses(std::string_view text, const std::string& source) {
  Lexer lexer(text, source);
  std::vector<Clause> clauses;
  std::size_t clause_line = 1;  // an unfinished clause at the end of the file is reported where it starts
  const auto fail = [&source, &clause_line](const Token& t, const std::string& what) {
    throw FormatError::AtLine(source, t.kind == Tok::kEnd ? clause_line : t.line,
                              "expected " + what + ", found " + Describe(t));
  };
  for (Token t = lexer.Next(); t.kind != Tok::kEnd; t = lexer.Next()) {
    Clause c;
    c.line = clause_line = t.line;
    if (t.kind == Tok::kNot) {
      c.denied = true;
      t = lexer.Next();
    }
    if (t.kind == Tok::kVariable)
      throw FormatError::AtLine(source, t.line, "a clause must start with a relation name (lower case), found " +
                                                    Describe(t));
    if (t.kind != Tok::kAtom) fail(t, "a relation name");
    c.name = t.text;
    t = lexer.Next();
    if (t.kind != Tok::kOpen) fail(t, "'(' after '" + c.name + "'");
    for (;;) {
      t = lexer.Next();
      if (t.kind == Tok::kVariable)
        throw FormatError::AtLine(source, t.line,
                                  "variables are not supported (" + Describe(t) +
                                      "); write facts with labels, and wildcard(L) for the paper's "
                                      "'X == nofeature' condition");
      if (t.kind != Tok::kAtom) fail(t, "a label");
      c.args.push_back(t.text);
      t = lexer.Next();
      if (t.kind == Tok::kClose) break;
      if (t.kind != Tok::kComma) fail(t, "',' or ')'");
    }
    t = lexer.Next();
    if (t.kind == Tok::kNeck)
      throw FormatError::AtLine(source, t.line,
                                "rules (':-') are not supported: write facts, and wildcard(L) for the "
                                "paper's 'X == nofeature' condition");
    if (t.kind != Tok::kDot)
      throw FormatError::AtLine(source, c.line,
                                "expected '.' at the end of the fact " + c.name + "(...), found " + Describe(t));
    clauses.push_back(std::move(c));
  }
  return clauses;
}

}  // namespace facet::semantic::detail
