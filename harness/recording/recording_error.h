// The one error type of the recording library: EGL, rendering, PNG and video failures, each as a
// single line that names what failed (and the file where there is one).
#pragma once

#include <stdexcept>

#include "common/input_error.h"

namespace sage {

class RecordingError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace sage
