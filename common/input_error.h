// The one error type of bad input: a file or field that cannot be used. Every module's error
// (scenario, model, data, harness, recording, tables) is one of these, so a program maps them all
// to its one-line message and exit status 2 in one place.
#pragma once

#include <stdexcept>
#include <string>

namespace sage {

// what(): "<file>: <field>: <problem>" or "<file>: <problem>", one line.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
