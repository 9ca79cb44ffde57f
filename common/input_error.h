// The one error type of bad input: a file or field that cannot be used. Every module's error
// (scenario, model, data, harness, recording, tables) is one of these, so a program maps them all
// to its one-line message and exit status 2 in one place.
#pragma once

#include <stdexcept>
#include <string>

namespace sage {

// `text` with every control character written as an escape (\n, \r, \t, \xHH), so that a
// message quoting bad input stays on one line.
inline std::string EscapeControlCharacters(const std::string& text) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      out += {'\\', 'x', kHex[u >> 4], kHex[u & 15]};
    } else {
      out += c;
    }
  }
  return out;
}

// what(): "<file>: <field>: <problem>" or "<file>: <problem>", always one line: keys and values
// quoted from the input may hold newlines (a JSON key "a\nb"), which are escaped here.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message)
      : std::runtime_error(EscapeControlCharacters(message)) {}
  explicit InputError(const char* message) : InputError(std::string(message)) {}
};

// Runs `read` and rethrows any other InputError as `Error` with the same message, so that a
// module's parser keeps its own error type while reading through the common JSON reader.
template <class Error, class Read>
auto ReadAs(Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const Error&) {
    throw;
  } catch (const InputError& e) {
    throw Error(e.what());
  }
}

}  // namespace sage
