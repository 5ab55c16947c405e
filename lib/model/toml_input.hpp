// Reading TOML input (run configurations, model files): parsing with a nesting limit, and the
// pieces of an error message (where a value is, what it is). Internal to the library.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace cellpotts::model::toml_input {

/// Parses `text` (named `source` in errors) after rejecting nesting deeper than any input
/// needs; io::config_error with file, line and column on a syntax error.
[[nodiscard]] toml::table parse(std::string_view text, std::string_view source);
/// The whole of a text file; io::config_error naming it (`what`: "config file", "model file").
[[nodiscard]] std::string read_file(const std::string& path, std::string_view what);
/// "source:line" of a node (no line for a --set override, a one-line document).
[[nodiscard]] std::string where(std::string_view source, const toml::node& node);
/// A value as a message quotes it.
[[nodiscard]] std::string show(const toml::node& node);

}  // namespace cellpotts::model::toml_input
