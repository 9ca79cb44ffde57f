// A strict reader for the plain-text tables of the datasets (whitespace- or
// comma-separated): one row at a time, every number checked to be complete and
// finite, errors as `<file>:<line>`.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace sage {

class TextTable {
 public:
  enum class Separator { kWhitespace, kComma };

  // Reads the whole file; throws DataError naming the file when it cannot be
  // read.
  TextTable(std::string path, Separator separator);

  // Advances to the next non-blank line; false at the end of the file. Strips a
  // trailing '\r'.
  bool Next();

  std::size_t line() const { return line_number_; }
  std::size_t size() const { return fields_.size(); }
  std::string_view Field(std::size_t i) const { return fields_.at(i); }
  const std::string& path() const { return path_; }

  // Throws unless the row has exactly `count` fields.
  void ExpectFields(std::size_t count) const;
  // The field as a finite double; `name` appears in the error ("x is not a
  // number: 'abc'").
  double Number(std::size_t i, std::string_view name) const;
  // A finite number that must be integral (accepts "780" and "780.0").
  long long Integer(std::size_t i, std::string_view name) const;
  // An integral number that fits an int.
  int Int(std::size_t i, std::string_view name) const;
  // On a header row: the index of each named column; throws naming a missing
  // one.
  std::vector<std::size_t> HeaderColumns(const std::vector<std::string_view>& names) const;

  [[noreturn]] void Fail(const std::string& what) const;

 private:
  std::string path_;
  Separator separator_;
  std::string text_;
  std::size_t cursor_ = 0;
  std::size_t line_number_ = 0;
  std::vector<std::string_view> fields_;
};

// Parses a complete, finite decimal number; false for anything else (empty,
// trailing junk, NaN, inf). Locale-independent.
bool ParseFiniteNumber(std::string_view text, double* value);

}  // namespace sage
