#include "common/json_document.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace sage {

std::string JsonChild(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string JsonElement(const std::string& path, size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

namespace {

using Json = nlohmann::json;

// JSON text to a DOM, with one-line errors. nlohmann's SAX interface is used so that syntax
// errors carry line and column and number overflows (1e999) and duplicate keys name their field.

class PathTrackingSax {
 public:
  PathTrackingSax(Json& root, const std::string& text, const std::string& source)
      : dom_(root, true), text_(text), source_(source) {}

  bool null() { return Scalar(dom_.null()); }
  bool boolean(bool v) { return Scalar(dom_.boolean(v)); }
  bool number_integer(Json::number_integer_t v) { return Scalar(dom_.number_integer(v)); }
  bool number_unsigned(Json::number_unsigned_t v) { return Scalar(dom_.number_unsigned(v)); }
  bool number_float(Json::number_float_t v, const Json::string_t& s) {
    if (!std::isfinite(v)) Fail("number " + s + " is not finite");
    return Scalar(dom_.number_float(v, s));
  }
  bool string(Json::string_t& v) { return Scalar(dom_.string(v)); }
  bool binary(Json::binary_t& v) { return Scalar(dom_.binary(v)); }
  bool start_object(std::size_t n) {
    frames_.push_back(Frame{true, {}, 0, {}});
    return dom_.start_object(n);
  }
  bool key(Json::string_t& k) {
    Frame& frame = frames_.back();
    frame.key = k;
    if (!frame.keys.insert(k).second) Fail("duplicate key");
    return dom_.key(k);
  }
  bool end_object() {
    frames_.pop_back();
    return Scalar(dom_.end_object());
  }
  bool start_array(std::size_t n) {
    frames_.push_back(Frame{false, {}, 0, {}});
    return dom_.start_array(n);
  }
  bool end_array() {
    frames_.pop_back();
    return Scalar(dom_.end_array());
  }
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& /*last_token*/, const Exception& ex) {
    if (ex.id == 406) Fail("number out of range (not finite)");  // out_of_range.406: overflow
    // "[json.exception.parse_error.101] parse error at line 2, column 10: syntax error ..."
    std::string what = ex.what();
    const size_t column = what.find("column ");
    const size_t colon = what.find(": ", column == std::string::npos ? 0 : column);
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw JsonDocumentError(source_ + ": " + LineColumn(position) + ": " + what);
  }

 private:
  struct Frame {
    bool object;
    std::string key;
    size_t index;
    std::set<std::string> keys;
  };

  bool Scalar(bool result) {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return result;
  }

  std::string Path() const {
    std::string path;
    for (const Frame& f : frames_) {
      path =
          f.object ? (f.key.empty() ? path : JsonChild(path, f.key)) : JsonElement(path, f.index);
    }
    return path.empty() ? "(top level)" : path;
  }

  std::string LineColumn(size_t position) const {
    // nlohmann reports the count of characters read, the offending one included.
    const size_t end = std::min(position, text_.size());
    size_t line = 1, line_start = 0;
    for (size_t i = 0; i + 1 < end; ++i) {
      if (text_[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(end - line_start);
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw JsonDocumentError(source_ + ": " + Path() + ": " + what);
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  const std::string& text_;
  const std::string& source_;
  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json ParseJsonDocument(const std::string& text, const std::string& source) {
  Json root;
  PathTrackingSax sax(root, text, source);
  if (!Json::sax_parse(text, &sax)) throw JsonDocumentError(source + ": not a JSON document");
  return root;
}

}  // namespace sage
