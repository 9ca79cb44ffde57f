#include "common/json_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/input_error.h"
#include "common/input_file.h"
#include "common/json_document.h"
#include "common/number_format.h"

namespace sage {

using Json = nlohmann::json;

const char* JsonTypeName(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}

// ---------------------------------------------------------------------------------------------
// JsonReader

void JsonReader::Fail(const std::string& path, const std::string& what) const {
  throw InputError(source_ + ": " + (path.empty() ? "(top level)" : path) + ": " + what);
}

void JsonReader::ExpectObject(const Json& value, const std::string& path) const {
  if (!value.is_object()) Fail(path, std::string("expected an object, got ") + JsonTypeName(value));
}

void JsonReader::CheckKeys(const Json& object, const std::string& path,
                           const std::vector<std::string_view>& allowed) const {
  for (const auto& item : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
    std::string list;
    for (const std::string_view key : allowed)
      list += (list.empty() ? "" : ", ") + std::string(key);
    Fail(JsonChild(path, item.key()), "unknown key (allowed: " + list + ")");
  }
}

const Json& JsonReader::Required(const Json& object, const std::string& path,
                                 const std::string& key) const {
  const auto it = object.find(key);
  if (it == object.end()) Fail(JsonChild(path, key), "missing required field");
  return *it;
}

const Json* JsonReader::Optional(const Json& object, const std::string& key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

double JsonReader::Number(const Json& value, const std::string& path) const {
  if (!value.is_number()) Fail(path, std::string("expected a number, got ") + JsonTypeName(value));
  const double v = value.get<double>();
  if (!std::isfinite(v)) Fail(path, "number is not finite");
  return v;
}

double JsonReader::Number(const Json& value, const std::string& path, double min,
                          double max) const {
  const double v = Number(value, path);
  if (v < min || v > max) {
    Fail(path,
         FormatNumber(v) + " is outside [" + FormatNumber(min) + ", " + FormatNumber(max) + "]");
  }
  return v;
}

double JsonReader::Positive(const Json& value, const std::string& path) const {
  const double v = Number(value, path);
  if (!(v > 0.0)) Fail(path, FormatNumber(v) + " must be positive");
  return v;
}

double JsonReader::NonNegative(const Json& value, const std::string& path) const {
  const double v = Number(value, path);
  if (v < 0.0) Fail(path, FormatNumber(v) + " must not be negative");
  return v;
}

int64_t JsonReader::Integer(const Json& value, const std::string& path, int64_t min,
                            int64_t max) const {
  if (!value.is_number_integer()) {
    Fail(path, std::string("expected an integer, got ") +
                   (value.is_number() ? FormatNumber(value.get<double>()) : JsonTypeName(value)));
  }
  if (value.is_number_unsigned() && value.get<uint64_t>() > static_cast<uint64_t>(INT64_MAX)) {
    Fail(path, std::to_string(value.get<uint64_t>()) + " is outside [" + std::to_string(min) +
                   ", " + std::to_string(max) + "]");
  }
  const int64_t v = value.get<int64_t>();
  if (v < min || v > max) {
    Fail(path, std::to_string(v) + " is outside [" + std::to_string(min) + ", " +
                   std::to_string(max) + "]");
  }
  return v;
}

uint64_t JsonReader::Unsigned(const Json& value, const std::string& path) const {
  if (!value.is_number_unsigned()) {
    Fail(path, std::string("expected a non-negative integer, got ") +
                   (value.is_number() ? FormatNumber(value.get<double>()) : JsonTypeName(value)));
  }
  return value.get<uint64_t>();
}

bool JsonReader::Bool(const Json& value, const std::string& path) const {
  if (!value.is_boolean()) {
    Fail(path, std::string("expected true or false, got ") + JsonTypeName(value));
  }
  return value.get<bool>();
}

std::string JsonReader::String(const Json& value, const std::string& path) const {
  if (!value.is_string()) Fail(path, std::string("expected a string, got ") + JsonTypeName(value));
  return value.get<std::string>();
}

std::string JsonReader::NonEmptyString(const Json& value, const std::string& path) const {
  std::string s = String(value, path);
  if (s.empty()) Fail(path, "must not be empty");
  return s;
}

const Json& JsonReader::Array(const Json& value, const std::string& path) const {
  if (!value.is_array()) Fail(path, std::string("expected an array, got ") + JsonTypeName(value));
  return value;
}

std::array<double, 2> JsonReader::Pair(const Json& value, const std::string& path) const {
  if (!value.is_array() || value.size() != 2) {
    Fail(path, std::string("expected an array of 2 numbers, got ") +
                   (value.is_array() ? "an array of " + std::to_string(value.size())
                                     : std::string(JsonTypeName(value))));
  }
  return {Number(value[0], JsonElement(path, 0)), Number(value[1], JsonElement(path, 1))};
}

std::vector<std::string> JsonReader::StringSet(const Json& value, const std::string& path,
                                               const std::vector<std::string>& allowed) const {
  const Json& array = Array(value, path);
  if (array.empty()) Fail(path, "must not be empty");
  std::vector<std::string> out;
  for (size_t i = 0; i < array.size(); ++i) {
    const std::string element = JsonElement(path, i);
    const std::string s = String(array[i], element);
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(element, "unknown '" + s + "' (known: " + list + ")");
    }
    if (std::find(out.begin(), out.end(), s) != out.end()) Fail(element, "duplicate '" + s + "'");
    out.push_back(s);
  }
  return out;
}

std::vector<int64_t> JsonReader::IntegerSet(const Json& value, const std::string& path, int64_t min,
                                            int64_t max) const {
  const Json& array = Array(value, path);
  if (array.empty()) Fail(path, "must not be empty");
  std::vector<int64_t> out;
  for (size_t i = 0; i < array.size(); ++i) {
    const std::string element = JsonElement(path, i);
    const int64_t x = Integer(array[i], element, min, max);
    if (std::find(out.begin(), out.end(), x) != out.end()) {
      Fail(element, "duplicate " + std::to_string(x));
    }
    out.push_back(x);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// JsonFields

JsonFields::JsonFields(const Json& object, std::string source, std::string path)
    : object_(object), reader_(std::move(source)), path_(std::move(path)) {
  reader_.ExpectObject(object_, path_);
}

std::string JsonFields::FieldName(const std::string& key) const { return JsonChild(path_, key); }

void JsonFields::Fail(const std::string& key, const std::string& problem) const {
  reader_.Fail(FieldName(key), problem);
}

bool JsonFields::Has(const std::string& key) const { return object_.contains(key); }

const Json* JsonFields::Find(const std::string& key, bool required) {
  seen_.insert(key);
  if (required) return &reader_.Required(object_, path_, key);
  return JsonReader::Optional(object_, key);
}

void JsonFields::Int(const std::string& key, int& value, int min, int max, bool required) {
  int64_t v = value;
  Int64(key, v, min, max, required);
  value = static_cast<int>(v);
}

void JsonFields::Int64(const std::string& key, int64_t& value, int64_t min, int64_t max,
                       bool required) {
  if (const Json* j = Find(key, required)) value = reader_.Integer(*j, FieldName(key), min, max);
}

void JsonFields::UInt64(const std::string& key, uint64_t& value, bool required) {
  if (const Json* j = Find(key, required)) value = reader_.Unsigned(*j, FieldName(key));
}

void JsonFields::Double(const std::string& key, double& value, double min, double max,
                        bool required) {
  if (const Json* j = Find(key, required)) value = reader_.Number(*j, FieldName(key), min, max);
}

void JsonFields::Bool(const std::string& key, bool& value, bool required) {
  if (const Json* j = Find(key, required)) value = reader_.Bool(*j, FieldName(key));
}

void JsonFields::String(const std::string& key, std::string& value, bool required) {
  if (const Json* j = Find(key, required)) value = reader_.String(*j, FieldName(key));
}

const Json& JsonFields::Object(const std::string& key, bool required) {
  static const Json kNull;
  const Json* j = Find(key, required);
  if (j == nullptr) return kNull;
  reader_.ExpectObject(*j, FieldName(key));
  return *j;
}

const Json& JsonFields::Array(const std::string& key, bool required) {
  static const Json kNull;
  const Json* j = Find(key, required);
  if (j == nullptr) return kNull;
  return reader_.Array(*j, FieldName(key));
}

const Json* JsonFields::Value(const std::string& key, bool required) { return Find(key, required); }

void JsonFields::Accept(const std::string& key) { seen_.insert(key); }

void JsonFields::RejectUnknown() const {
  reader_.CheckKeys(object_, path_, std::vector<std::string_view>(seen_.begin(), seen_.end()));
}

nlohmann::json ReadJsonFile(const std::string& path) {
  return ParseJsonDocument(ReadInputFile(path), path);
}

}  // namespace sage
