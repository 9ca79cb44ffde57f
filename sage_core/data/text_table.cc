#include "sage_core/data/text_table.h"

#include <charconv>
#include <climits>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/input_error.h"
#include "common/input_file.h"
#include "sage_core/data/data_error.h"

namespace sage {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string Quoted(std::string_view text) {
  constexpr std::size_t kMaxShown = 40;
  std::string shown(text.substr(0, kMaxShown));
  if (text.size() > kMaxShown) shown += "...";
  return "'" + shown + "'";
}

}  // namespace

bool ParseFiniteNumber(std::string_view text, double* value) {
  if (text.empty()) return false;
  // std::from_chars rejects a leading '+', which no dataset writes; keep it
  // strict.
  const char* begin = text.data();
  const char* end = begin + text.size();
  double parsed = 0.0;
  const auto [ptr, error] = std::from_chars(begin, end, parsed);
  if (error != std::errc() || ptr != end || !std::isfinite(parsed)) return false;
  *value = parsed;
  return true;
}

TextTable::TextTable(std::string path, Separator separator)
    : path_(std::move(path)), separator_(separator) {
  text_ = ReadAs<DataError>([&] { return ReadInputFile(path_, kMaxDataInputBytes); });
}

bool TextTable::Next() {
  while (cursor_ < text_.size()) {
    std::size_t end = text_.find('\n', cursor_);
    if (end == std::string::npos) end = text_.size();
    std::string_view line(text_.data() + cursor_, end - cursor_);
    cursor_ = end + 1;
    ++line_number_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

    fields_.clear();
    if (separator_ == Separator::kWhitespace) {
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && IsBlank(line[i])) ++i;
        const std::size_t start = i;
        while (i < line.size() && !IsBlank(line[i])) ++i;
        if (i > start) fields_.push_back(line.substr(start, i - start));
      }
    } else {
      bool blank = true;
      for (char c : line) blank = blank && IsBlank(c);
      if (blank) continue;
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = line.find(',', start);
        std::string_view field = line.substr(
            start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
        while (!field.empty() && IsBlank(field.front())) field.remove_prefix(1);
        while (!field.empty() && IsBlank(field.back())) field.remove_suffix(1);
        fields_.push_back(field);
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
    }
    if (!fields_.empty()) return true;
  }
  fields_.clear();
  return false;
}

void TextTable::ExpectFields(std::size_t count) const {
  if (fields_.size() < count) {
    Fail("missing column: expected " + std::to_string(count) + " columns, got " +
         std::to_string(fields_.size()));
  }
  if (fields_.size() > count) {
    Fail("extra column: expected " + std::to_string(count) + " columns, got " +
         std::to_string(fields_.size()));
  }
}

double TextTable::Number(std::size_t i, std::string_view name) const {
  if (i >= fields_.size()) Fail("missing column " + std::string(name));
  double value = 0.0;
  if (!ParseFiniteNumber(fields_[i], &value)) {
    Fail(std::string(name) + " is not a finite number: " + Quoted(fields_[i]));
  }
  return value;
}

long long TextTable::Integer(std::size_t i, std::string_view name) const {
  const double value = Number(i, name);
  // 2^53: beyond it doubles no longer hold every integer.
  if (value != std::floor(value) || std::fabs(value) > 9007199254740992.0) {
    Fail(std::string(name) + " is not an integer: " + Quoted(fields_[i]));
  }
  return static_cast<long long>(value);
}

int TextTable::Int(std::size_t i, std::string_view name) const {
  const long long value = Integer(i, name);
  if (value < INT_MIN || value > INT_MAX) Fail(std::string(name) + " is out of range");
  return static_cast<int>(value);
}

std::vector<std::size_t> TextTable::HeaderColumns(
    const std::vector<std::string_view>& names) const {
  std::vector<std::size_t> columns;
  for (std::string_view name : names) {
    std::size_t found = fields_.size();
    for (std::size_t i = 0; i < fields_.size() && found == fields_.size(); ++i) {
      if (fields_[i] == name) found = i;
    }
    if (found == fields_.size()) Fail("header has no column '" + std::string(name) + "'");
    columns.push_back(found);
  }
  return columns;
}

void TextTable::Fail(const std::string& what) const { ThrowRowError(path_, line_number_, what); }

}  // namespace sage
