// Strict reading of JSON objects for configs and scene files: typed fields with range checks,
// defaults for missing fields, and a one-line ModelError naming the source and the dotted field
// path for a wrong type, a bad value or an unknown field.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace sage {

class JsonFields {
 public:
  // `what` names the source (a file name), `path` is the dotted path of `object` in it.
  JsonFields(const nlohmann::json& object, std::string what, std::string path);

  bool Has(const std::string& key) const;
  // Each reader leaves `value` unchanged when the key is absent (unless required).
  void Int(const std::string& key, int& value, int min, int max, bool required = false);
  void Int64(const std::string& key, int64_t& value, int64_t min, int64_t max,
             bool required = false);
  void UInt64(const std::string& key, uint64_t& value, bool required = false);
  void Double(const std::string& key, double& value, double min, double max, bool required = false);
  void Bool(const std::string& key, bool& value, bool required = false);
  void String(const std::string& key, std::string& value, bool required = false);
  // The sub-object (required to be an object when present); null json when absent.
  const nlohmann::json& Object(const std::string& key, bool required = false);
  const nlohmann::json& Array(const std::string& key, bool required = false);
  // Marks a key as known without reading it.
  void Accept(const std::string& key);
  // Throws for the first key that no reader asked for.
  void RejectUnknown() const;

  std::string FieldName(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;

 private:
  const nlohmann::json* Find(const std::string& key, bool required);

  const nlohmann::json& object_;
  std::string what_;
  std::string path_;
  std::set<std::string> seen_;
};

// Reads a whole JSON file; ModelError "<file>: ..." when missing or not valid JSON.
nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace sage
