// The one exception type of the SAGE model library: bad configs, checkpoints, scene files and
// inputs. Its message is one line naming the file (or config) and the field or tensor.
#pragma once

#include <stdexcept>

#include "common/input_error.h"

namespace sage {

class ModelError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace sage
