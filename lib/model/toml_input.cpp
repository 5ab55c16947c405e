#include "toml_input.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "cellpotts/io/files.hpp"

namespace cellpotts::model::toml_input {

using io::config_error;

namespace {

/// Rejects documents nested deeper than any configuration needs, before the parser (which,
/// like our table walk, recurses once per level) sees them. Depth counts open brackets and
/// braces plus the dots of the key being read, outside strings and comments.
void check_nesting(std::string_view text, std::string_view source) {
  constexpr int limit = 32;
  int brackets = 0, dots = 0, line = 1;
  bool in_key = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n') {
      ++line, dots = 0, in_key = true;
      continue;
    }
    if (ch == '#') {  // a comment runs to the end of the line
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (ch == '"' || ch == '\'') {  // skip a string (basic, literal, or multi-line)
      const bool triple = text.substr(i, 3) == std::string(3, ch);
      const std::string close = triple ? std::string(3, ch) : std::string(1, ch);
      std::size_t j = i + close.size();
      while (j < text.size() && text.substr(j, close.size()) != close) {
        if (text[j] == '\n') {
          if (!triple) break;  // an unterminated one-line string: the parser will say so
          ++line;
        }
        j += ch == '"' && text[j] == '\\' ? 2 : 1;
      }
      i = std::min(text.size(), j + close.size()) - 1;
      continue;
    }
    if (ch == '[' || ch == '{') ++brackets, in_key = ch == '{' || in_key;
    else if (ch == ']' || ch == '}') brackets = std::max(0, brackets - 1);
    else if (ch == '=') in_key = false, dots = 0;
    else if (ch == ',') in_key = brackets > 0, dots = 0;
    else if (ch == '.' && in_key) ++dots;
    if (brackets + dots > limit)
      throw config_error(std::string(source) + ":" + std::to_string(line) + ": nested more than " + std::to_string(limit) +
                         " levels deep (no input of ours is nested deeper than 4)");
  }
}

}  // namespace

toml::table parse(std::string_view text, std::string_view source) {
  check_nesting(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw config_error(std::string(source) + ":" + std::to_string(e.source().begin.line) + ":" +
                       std::to_string(e.source().begin.column) + ": TOML syntax error: " + std::string(e.description()));
  }
}

std::string read_file(const std::string& path, std::string_view what) {
  std::ifstream in(path);
  if (!in) throw config_error(path + ": cannot open the " + std::string(what));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string where(std::string_view source, const toml::node& node) {
  std::string s(source);
  const bool from_command_line = source.rfind("--set", 0) == 0;  // a one-line document: no line number
  if (!from_command_line && node.source().begin.line > 0) s += ":" + std::to_string(node.source().begin.line);
  return s;
}

std::string show(const toml::node& node) {
  std::ostringstream os;
  node.visit([&](const auto& n) {
    if constexpr (toml::is_string<decltype(n)>) os << '"' << n.get() << '"';
    else if constexpr (toml::is_table<decltype(n)>) os << "{table}";
    else if constexpr (toml::is_array<decltype(n)>) os << "[array]";
    else os << n;
  });
  return os.str();
}

}  // namespace cellpotts::model::toml_input
