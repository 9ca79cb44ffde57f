// The one error type of the recording library: EGL, rendering, PNG and video failures, each as a
// single line that names what failed (and the file where there is one).
#pragma once

#include <stdexcept>

namespace sage {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sage
