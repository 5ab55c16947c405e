// The examples' command lines, one way for all of them: `--help` prints the usage and every
// option with its default; an unknown option, a missing value or a value that is not of the
// option's type is an error (exit 2), never ignored.
//
//   example::command_line cl("030-cell-sorting-2d", "Graner-Glazier cell sorting");
//   cl.option("--mcs", mcs, "Monte Carlo steps");
//   if (!cl.parse(argc, argv)) return cl.exit_code();   // --help, or a bad command line
#pragma once

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace example {

class command_line {
 public:
  command_line(std::string program, std::string summary) : program_(std::move(program)), summary_(std::move(summary)) {}

  /// An option with a value, stored into `target` (an integer, a double or a string); the
  /// target's value before parse() is the default that --help shows.
  template <class T>
  command_line& option(std::string flag, T& target, std::string help) {
    options_.push_back({std::move(flag), std::move(help), show(target), [&target, this](const std::string& f, const char* v) { read(f, v, target); }});
    return *this;
  }

  /// False when the program should stop: after --help (exit code 0) or a bad command line
  /// (message on stderr, exit code 2).
  bool parse(int argc, char** argv) {
    try {
      for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
          print_usage(stdout);
          code_ = 0;
          return false;
        }
        const entry* e = find(a);
        if (!e) throw std::invalid_argument("unknown option '" + a + "'");
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        e->read(a, argv[++i]);
      }
      return true;
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "%s: %s (%s --help lists the options)\n", program_.c_str(), e.what(), program_.c_str());
      code_ = 2;
      return false;
    }
  }
  [[nodiscard]] int exit_code() const noexcept { return code_; }

  void print_usage(std::FILE* to) const {
    std::fprintf(to, "%s: %s\nusage: %s [options]\n", program_.c_str(), summary_.c_str(), program_.c_str());
    for (const auto& e : options_) std::fprintf(to, "  %-22s %s (default %s)\n", e.flag.c_str(), e.help.c_str(), e.shown.c_str());
    std::fprintf(to, "  %-22s this text\n", "--help");
  }

 private:
  struct entry {
    std::string flag, help, shown;
    std::function<void(const std::string&, const char*)> read;
  };
  [[nodiscard]] const entry* find(const std::string& flag) const {
    for (const auto& e : options_)
      if (e.flag == flag) return &e;
    return nullptr;
  }
  template <class T>
  static std::string show(const T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      return v.empty() ? "none" : v;
    } else if constexpr (std::is_floating_point_v<T>) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
      return buf;
    } else {
      return std::to_string(v);
    }
  }
  template <class T>
  static void read(const std::string& flag, const char* text, T& target) {
    const std::string_view s = text;
    if constexpr (std::is_same_v<T, std::string>) {
      target = text;
    } else if constexpr (std::is_floating_point_v<T>) {
      char* end = nullptr;
      const double v = std::strtod(text, &end);
      if (s.empty() || end != text + s.size()) throw std::invalid_argument(flag + ": '" + text + "' is not a number");
      target = static_cast<T>(v);
    } else {
      T v{};
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw std::invalid_argument(flag + ": '" + text + "' is not " + (std::is_signed_v<T> ? "an integer" : "a non-negative integer") +
                                    " in range");
      target = v;
    }
  }

  std::string program_, summary_;
  std::vector<entry> options_;
  int code_ = 0;
};

}  // namespace example
