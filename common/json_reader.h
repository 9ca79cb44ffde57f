// The one strict reader of JSON input (scenarios, configs, suites, scene and plan files): typed
// values with range checks, unknown keys refused, and every problem a one-line InputError
// "<file>: <field>: <what>" whose field is the JSON path ("robots[0].goal").
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace sage {

// "an object", "a number", ...: what a value is, for "expected X, got Y".
const char* JsonTypeName(const nlohmann::json& value);

// Value-level reading: each function reads one value found at `path` (JsonChild and
// JsonElement notation) and names that path in its error.
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  // Throws InputError "<source>: <path>: <what>" ("(top level)" for the empty path).
  [[noreturn]] void Fail(const std::string& path, const std::string& what) const;

  void ExpectObject(const nlohmann::json& value, const std::string& path) const;
  // Rejects keys outside `allowed` (a typo must not silently mean the default).
  void CheckKeys(const nlohmann::json& object, const std::string& path,
                 const std::vector<std::string_view>& allowed) const;
  const nlohmann::json& Required(const nlohmann::json& object, const std::string& path,
                                 const std::string& key) const;
  static const nlohmann::json* Optional(const nlohmann::json& object, const std::string& key);

  double Number(const nlohmann::json& value, const std::string& path) const;  // finite
  double Number(const nlohmann::json& value, const std::string& path, double min, double max) const;
  double Positive(const nlohmann::json& value, const std::string& path) const;
  double NonNegative(const nlohmann::json& value, const std::string& path) const;
  int64_t Integer(const nlohmann::json& value, const std::string& path, int64_t min,
                  int64_t max) const;
  uint64_t Unsigned(const nlohmann::json& value, const std::string& path) const;
  bool Bool(const nlohmann::json& value, const std::string& path) const;
  std::string String(const nlohmann::json& value, const std::string& path) const;
  std::string NonEmptyString(const nlohmann::json& value, const std::string& path) const;
  const nlohmann::json& Array(const nlohmann::json& value, const std::string& path) const;
  // [x, y] of two finite numbers.
  std::array<double, 2> Pair(const nlohmann::json& value, const std::string& path) const;
  // A non-empty array of distinct strings, each one of `allowed` (any string when it is empty).
  std::vector<std::string> StringSet(const nlohmann::json& value, const std::string& path,
                                     const std::vector<std::string>& allowed) const;
  // A non-empty array of distinct integers in [min, max].
  std::vector<int64_t> IntegerSet(const nlohmann::json& value, const std::string& path, int64_t min,
                                  int64_t max) const;

 private:
  std::string source_;
};

// Object-level reading of configs: each reader looks a key up in one object, leaves `value`
// unchanged when the key is absent (unless required) and remembers the key, so that
// RejectUnknown refuses every key no reader asked for.
class JsonFields {
 public:
  // `source` names the file, `path` is the JSON path of `object` in it ("" for the document).
  JsonFields(const nlohmann::json& object, std::string source, std::string path);

  bool Has(const std::string& key) const;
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
  // The raw value of `key` (null when absent and not required), marked as read.
  const nlohmann::json* Value(const std::string& key, bool required = false);
  // Marks a key as known without reading it.
  void Accept(const std::string& key);
  // Throws for the first key that no reader asked for.
  void RejectUnknown() const;

  // The JSON path of `key` in the document.
  std::string FieldName(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;
  const JsonReader& reader() const { return reader_; }

 private:
  const nlohmann::json* Find(const std::string& key, bool required);

  const nlohmann::json& object_;
  JsonReader reader_;
  std::string path_;
  std::set<std::string> seen_;
};

// Reads and parses a whole JSON file (ParseJsonDocument: duplicate keys and non-finite numbers
// refused); InputError "<file>: ..." when it cannot be read or parsed.
nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace sage
