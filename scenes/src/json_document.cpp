#include "json_document.h"

#include <covariant/util/input_error.h>

#include <optional>
#include <utility>
#include <vector>

#include "counting_iterator.h"
#include "text_location.h"

namespace covariant {

namespace {

// nlohmann's text repeats its own position; keep only the description.
std::string parseErrorMessage(const std::string& what) {
  const std::size_t column = what.find("column ");
  const std::size_t colon = what.find(": ", column == std::string::npos ? 0 : column);
  if (column != std::string::npos && colon != std::string::npos) return what.substr(colon + 2);
  const std::size_t bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

// The opening quote of the string token whose closing quote is the byte before `end`.
std::size_t openingQuote(const std::string& text, std::size_t end) {
  std::size_t i = end >= 2 ? end - 2 : 0;
  for (; i > 0; --i) {
    if (text[i] != '"') continue;
    std::size_t backslashes = 0;
    while (backslashes < i && text[i - 1 - backslashes] == '\\') ++backslashes;
    if (backslashes % 2 == 0) return i;
  }
  return i;
}

// Builds the document from nlohmann's SAX events. Unlike json::parse it keeps the byte position
// of every error (number overflow included) and rejects duplicate keys.
template <class Json>
class DomBuilder {
 public:
  Json root;
  std::optional<std::size_t> errorOffset;  // 0-based byte of the syntax error
  std::string errorMessage;
  std::optional<std::string> duplicatePointer;
  std::size_t duplicateEnd = 0;       // bytes read when the duplicate key came: just past it
  const std::size_t* read = nullptr;  // the parse's byte count
  const StreamedArray<Json>* streamed = nullptr;

  bool null() { return add(Json(nullptr)); }
  bool boolean(bool value) { return add(Json(value)); }
  bool number_integer(typename Json::number_integer_t value) { return add(Json(value)); }
  bool number_unsigned(typename Json::number_unsigned_t value) { return add(Json(value)); }
  bool number_float(typename Json::number_float_t value, const typename Json::string_t&) {
    return add(Json(value));
  }
  bool string(typename Json::string_t& value) { return add(Json(std::move(value))); }
  bool binary(typename Json::binary_t& value) { return add(Json::binary(std::move(value))); }

  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(typename Json::string_t& key) {
    Json& object = *open_.back().container;
    if (object.contains(key)) {
      duplicatePointer = pointerOfOpen() + "/" + escapePointerToken(key);
      duplicateEnd = read ? *read : 0;
      errorMessage = "duplicate key \"" + key + "\"";
      return false;
    }
    open_.back().key = key;
    slot_ = &object[key];
    return true;
  }

  bool parse_error(std::size_t position, const std::string& lastToken,
                   const typename Json::exception& e) {
    // Overflowing numbers are reported after the token; point at its first character instead.
    const bool overflow = e.id == 406 && lastToken.size() <= position;
    errorOffset = overflow ? position - lastToken.size() : (position > 0 ? position - 1 : 0);
    errorMessage = parseErrorMessage(e.what());
    // A number that overflows is a meaning error at a place the document has: name it.
    if (overflow && !open_.empty()) errorPointer = pointerOfValue();
    return false;
  }

  std::optional<std::string> errorPointer;  // the overflowing number's JSON pointer

 private:
  struct Open {
    Json* container;
    std::string key;       // objects: the key of the member being read
    bool element = false;  // an element of the streamed array
  };

  Json* place(Json&& value) {
    if (open_.empty()) {
      root = std::move(value);
      return &root;
    }
    Json& parent = *open_.back().container;
    if (parent.is_array()) {
      parent.push_back(std::move(value));
      return &parent.back();
    }
    *slot_ = std::move(value);
    return slot_;
  }

  // Inside the streamed array itself (root object > its key > this array).
  bool inStreamedArray() const {
    return streamed && open_.size() == 2 && open_[0].container == &root &&
           open_[0].key == streamed->key && open_[1].container->is_array();
  }

  // Hands the streamed array's last element over and keeps null in its place.
  void deliver(Json& array) {
    Json& element = array.back();
    streamed->sink(element, array.size() - 1);
    element = nullptr;
  }

  bool add(Json&& value) {
    place(std::move(value));
    if (inStreamedArray()) deliver(*open_.back().container);
    return true;
  }

  bool open(Json&& container) {
    const bool element = inStreamedArray();
    // Pointers into a parent stay valid: it gains no members while this child is open.
    open_.push_back(Open{place(std::move(container)), {}, element});
    return true;
  }

  bool close() {
    const bool element = open_.back().element;
    open_.pop_back();
    if (element) deliver(*open_.back().container);
    return true;
  }

  std::string pointerOfOpen() const {
    std::string out;
    for (std::size_t i = 0; i + 1 < open_.size(); ++i) {
      const Json& c = *open_[i].container;
      out +=
          "/" + (c.is_object() ? escapePointerToken(open_[i].key) : std::to_string(c.size() - 1));
    }
    return out;
  }

  // The pointer of the value being read inside the open container: the object's member, or the
  // array's next element.
  std::string pointerOfValue() const {
    const Json& c = *open_.back().container;
    return pointerOfOpen() + "/" +
           (c.is_object() ? escapePointerToken(open_.back().key) : std::to_string(c.size()));
  }

  std::vector<Open> open_;
  Json* slot_ = nullptr;
};

}  // namespace

std::string escapePointerToken(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::vector<std::string> pointerTokens(const std::string& pointer) {
  std::vector<std::string> tokens;
  for (std::size_t i = 0; i < pointer.size(); ++i) {
    if (pointer[i] == '/' || tokens.empty()) {
      tokens.emplace_back();
    } else if (pointer[i] == '~' && i + 1 < pointer.size()) {
      tokens.back() += pointer[++i] == '1' ? '/' : '~';
    } else {
      tokens.back() += pointer[i];
    }
  }
  return tokens;
}

std::string locationOf(const std::string& file, const std::string& pointer) {
  if (file.empty()) return pointer;
  return pointer.empty() ? file : file + ": " + pointer;
}

namespace {

template <class Json>
Json parseDocument(const std::string& text, const std::string& file, const std::string& context,
                   const StreamedArray<Json>* streamed) {
  DomBuilder<Json> builder;
  std::size_t read = 0;
  builder.read = &read;
  builder.streamed = streamed;
  if (!Json::sax_parse(CountingIterator(text.data(), &read),
                       CountingIterator(text.data() + text.size(), &read), &builder)) {
    if (builder.duplicatePointer)
      throw InputError(textLocation(file, text, openingQuote(text, builder.duplicateEnd)) + ": " +
                           *builder.duplicatePointer,
                       context + builder.errorMessage);
    const std::string place = textLocation(file, text, builder.errorOffset.value_or(text.size()));
    throw InputError(builder.errorPointer ? place + ": " + *builder.errorPointer : place,
                     context + builder.errorMessage);
  }
  return std::move(builder.root);
}

}  // namespace

template <class Json>
Json parseJsonDocument(const std::string& text, const std::string& file,
                       const std::string& context) {
  return parseDocument<Json>(text, file, context, nullptr);
}

template <class Json>
Json parseJsonDocument(const std::string& text, const std::string& file,
                       const StreamedArray<Json>& streamed) {
  return parseDocument<Json>(text, file, "", &streamed);
}

template nlohmann::json parseJsonDocument<nlohmann::json>(const std::string&, const std::string&,
                                                          const std::string&);
template nlohmann::ordered_json parseJsonDocument<nlohmann::ordered_json>(const std::string&,
                                                                          const std::string&,
                                                                          const std::string&);
template nlohmann::ordered_json parseJsonDocument<nlohmann::ordered_json>(
    const std::string&, const std::string&, const StreamedArray<nlohmann::ordered_json>&);

}  // namespace covariant
