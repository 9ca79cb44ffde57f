// The one exception type of the SAGE model library: bad configs, checkpoints, scene files and
// inputs. Its message is one line naming the file (or config) and the field or tensor.
#pragma once

#include <stdexcept>

namespace sage {

class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sage
