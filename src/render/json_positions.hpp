// Private: nlohmann-json parsing that also records where each key and array element is in the
// text, so that scene errors found *after* parsing (a wrong type, an unknown key) can still say
// file:line:column. nlohmann-json 3.11 keeps no positions, so the text is fed through an
// iterator that counts the characters the parser has consumed, and the parser's callback
// reads that count at each key and element. The parsing itself is entirely nlohmann's.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <iterator>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace dgtex::render::detail {

struct TextPosition {
  int line = 1;
  int column = 1;
};

/// Paths are written as in error messages: `objects[2].material`, `camera.eye[1]`.
class JsonPositions {
 public:
  void record(const std::string& path, std::size_t offset) { offsets_.emplace(path, offset); }
  /// The position of `path`, or of its nearest recorded ancestor (the root: 1:1).
  TextPosition find(std::string path, std::string_view text) const;
  static TextPosition at(std::string_view text, std::size_t offset);

 private:
  std::unordered_map<std::string, std::size_t> offsets_;
};

/// A char iterator that publishes how far the parser has read.
class CountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator() = default;
  CountingIterator(const char* p, const char* base, std::size_t* consumed)
      : p_(p), base_(base), consumed_(consumed) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    *consumed_ = std::size_t(p_ - base_);
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }

 private:
  const char* p_ = nullptr;
  const char* base_ = nullptr;
  std::size_t* consumed_ = nullptr;
};

/// A key that appears twice in one object: nlohmann-json would keep the last silently, so that
/// a scene with a pasted-in second "camera" renders with half of what it says.
struct DuplicateKey {
  std::string path;    ///< the key, as in error messages
  std::size_t offset;  ///< where its second occurrence starts
  std::size_t first;   ///< where its first did
};

/// Anything else that stops the parse where the text is at fault, with where: a number out of
/// double's range (nlohmann says only "number overflow", no position), or nesting deeper than
/// kMaxDepth (the position paths would cost memory quadratic in the depth).
struct ParseFailure {
  std::size_t offset;
  std::string what;
};

/// Objects and arrays nested deeper than this are refused (a scene needs about 6).
inline constexpr std::size_t kMaxJsonDepth = 128;

/// Parses `text` (throws nlohmann::json::parse_error, DuplicateKey or ParseFailure) and fills
/// `positions`.
nlohmann::json parse_with_positions(std::string_view text, JsonPositions& positions);

}  // namespace dgtex::render::detail
