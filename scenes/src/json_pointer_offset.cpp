#include "json_pointer_offset.h"

#include <iterator>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "counting_iterator.h"
#include "json_document.h"
#include "text_location.h"

namespace covariant {

namespace {

// Follows the parse down the pointer's path. An event comes when the lexer has read its token
// (and, after a number, one byte more), so a value or key starts at the first byte after the
// previous event's that is no blank or separator.
class PointerFinder : public nlohmann::json_sax<nlohmann::json> {
 public:
  PointerFinder(const std::string& text, const std::string& pointer, const std::size_t* read)
      : text_(text), tokens_(pointerTokens(pointer)), read_(read) {}

  std::size_t offset() const { return offset_; }

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override { return arrive(key == token()); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  struct Frame {
    bool array;
    std::size_t elements;
  };

  // Whether the entry starting now (a key, or an array element) is the next token of the path.
  bool onPath() const { return matched_ + 1 == open_.size() && matched_ < tokens_.size(); }
  const std::string& token() const {
    static const std::string none;
    return onPath() ? tokens_[matched_] : none;
  }

  bool arrive(bool matches) {
    if (matches && onPath()) {
      offset_ = entryStart();
      ++matched_;
    }
    last_ = *read_;
    return matched_ < tokens_.size();  // found: stop reading
  }

  // Array elements arrive as values; object members arrived at their key.
  bool enter() {
    if (open_.empty()) {
      offset_ = entryStart();
      return !tokens_.empty();
    }
    Frame& frame = open_.back();
    if (!frame.array) return true;
    return arrive(std::to_string(frame.elements++) == token());
  }

  bool value() {
    const bool more = enter();
    last_ = *read_;
    return more && matched_ < open_.size();  // a matched scalar has nothing below it
  }

  bool open(bool array) {
    const bool more = enter();
    open_.push_back(Frame{array, 0});
    last_ = *read_;
    return more;
  }

  bool close() {
    open_.pop_back();
    last_ = *read_;
    // Leaving the container the path went into: the rest of the path does not exist.
    return open_.size() > matched_;
  }

  std::size_t entryStart() const {
    std::size_t at = last_;
    constexpr std::string_view kBetween = " \t\r\n,:";
    while (at < text_.size() && kBetween.find(text_[at]) != std::string_view::npos) ++at;
    return at;
  }

  const std::string& text_;
  std::vector<std::string> tokens_;
  const std::size_t* read_;
  std::vector<Frame> open_;
  std::size_t matched_ = 0;  // leading tokens of the path that the open entries match
  std::size_t last_ = 0;     // bytes read at the previous event
  std::size_t offset_ = 0;
};

}  // namespace

std::size_t jsonPointerOffset(const std::string& text, const std::string& pointer) {
  std::size_t read = 0;
  PointerFinder finder(text, pointer, &read);
  nlohmann::json::sax_parse(CountingIterator(text.data(), &read),
                            CountingIterator(text.data() + text.size(), &read), &finder);
  return finder.offset();
}

std::string pointerLocation(const std::string& file, const std::string& text,
                            const std::string& pointer) {
  const std::string where = textLocation(file, text, jsonPointerOffset(text, pointer));
  return pointer.empty() ? where : where + ": " + pointer;
}

}  // namespace covariant
