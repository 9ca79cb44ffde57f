// One-line-error JSON parsing shared by every file format of the project (scenarios, plan files).
// Errors name the file and the JSON path of the offending field, or the line and column.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "common/input_error.h"

namespace sage {

class JsonDocumentError : public InputError {
 public:
  using InputError::InputError;
};

// Parses `text` read from `source` into a DOM. Throws JsonDocumentError "<source>: <path>: <what>"
// for non-finite numbers (1e999) and duplicate keys, "<source>: line L, column C: <what>" for
// syntax errors.
nlohmann::json ParseJsonDocument(const std::string& text, const std::string& source);

// "a.b" and "a[3]": the path notation of every error message.
std::string JsonChild(const std::string& path, const std::string& key);
std::string JsonElement(const std::string& path, size_t index);

}  // namespace sage
