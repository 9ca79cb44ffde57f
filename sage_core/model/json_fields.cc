#include "sage_core/model/json_fields.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sage_core/model/model_error.h"

namespace sage {

JsonFields::JsonFields(const nlohmann::json& object, std::string what, std::string path)
    : object_(object), what_(std::move(what)), path_(std::move(path)) {
  if (!object_.is_object()) {
    throw ModelError(what_ + ": " +
                     (path_.empty() ? std::string("the document") : "field '" + path_ + "'") +
                     " must be a JSON object");
  }
}

std::string JsonFields::FieldName(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void JsonFields::Fail(const std::string& key, const std::string& problem) const {
  throw ModelError(what_ + ": field '" + FieldName(key) + "' " + problem);
}

bool JsonFields::Has(const std::string& key) const { return object_.contains(key); }

const nlohmann::json* JsonFields::Find(const std::string& key, bool required) {
  seen_.insert(key);
  auto it = object_.find(key);
  if (it == object_.end()) {
    if (required) Fail(key, "is missing");
    return nullptr;
  }
  return &*it;
}

void JsonFields::Int(const std::string& key, int& value, int min, int max, bool required) {
  int64_t v = value;
  Int64(key, v, min, max, required);
  value = static_cast<int>(v);
}

void JsonFields::Int64(const std::string& key, int64_t& value, int64_t min, int64_t max,
                       bool required) {
  const nlohmann::json* j = Find(key, required);
  if (j == nullptr) return;
  if (!j->is_number_integer()) Fail(key, "must be an integer");
  const int64_t v = j->get<int64_t>();
  if (v < min || v > max) {
    Fail(key, "is " + std::to_string(v) + ", must be in [" + std::to_string(min) + ", " +
                  std::to_string(max) + "]");
  }
  value = v;
}

void JsonFields::UInt64(const std::string& key, uint64_t& value, bool required) {
  const nlohmann::json* j = Find(key, required);
  if (j == nullptr) return;
  if (!j->is_number_integer() ||
      (j->is_number_integer() && !j->is_number_unsigned() && j->get<int64_t>() < 0)) {
    Fail(key, "must be a non-negative integer");
  }
  value = j->get<uint64_t>();
}

void JsonFields::Double(const std::string& key, double& value, double min, double max,
                        bool required) {
  const nlohmann::json* j = Find(key, required);
  if (j == nullptr) return;
  if (!j->is_number()) Fail(key, "must be a number");
  const double v = j->get<double>();
  if (!std::isfinite(v)) Fail(key, "must be finite");
  if (v < min || v > max) {
    std::ostringstream s;
    s << "is " << v << ", must be in [" << min << ", " << max << "]";
    Fail(key, s.str());
  }
  value = v;
}

void JsonFields::Bool(const std::string& key, bool& value, bool required) {
  const nlohmann::json* j = Find(key, required);
  if (j == nullptr) return;
  if (!j->is_boolean()) Fail(key, "must be true or false");
  value = j->get<bool>();
}

void JsonFields::String(const std::string& key, std::string& value, bool required) {
  const nlohmann::json* j = Find(key, required);
  if (j == nullptr) return;
  if (!j->is_string()) Fail(key, "must be a string");
  value = j->get<std::string>();
}

const nlohmann::json& JsonFields::Object(const std::string& key, bool required) {
  static const nlohmann::json kNull;
  const nlohmann::json* j = Find(key, required);
  if (j == nullptr) return kNull;
  if (!j->is_object()) Fail(key, "must be a JSON object");
  return *j;
}

const nlohmann::json& JsonFields::Array(const std::string& key, bool required) {
  static const nlohmann::json kNull;
  const nlohmann::json* j = Find(key, required);
  if (j == nullptr) return kNull;
  if (!j->is_array()) Fail(key, "must be a JSON array");
  return *j;
}

void JsonFields::Accept(const std::string& key) { seen_.insert(key); }

void JsonFields::RejectUnknown() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (seen_.count(it.key()) == 0) Fail(it.key(), "is not a known field");
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw ModelError(path + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
}

}  // namespace sage
