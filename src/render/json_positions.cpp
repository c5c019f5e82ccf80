#include "json_positions.hpp"

#include <algorithm>
#include <vector>

namespace dgtex::render::detail {

TextPosition JsonPositions::at(std::string_view text, std::size_t offset) {
  TextPosition p;
  offset = std::min(offset, text.size());
  for (std::size_t k = 0; k < offset; ++k) {
    if (text[k] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

TextPosition JsonPositions::find(std::string path, std::string_view text) const {
  while (true) {
    if (auto it = offsets_.find(path); it != offsets_.end()) return at(text, it->second);
    const std::size_t cut = path.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) return {};
    path.resize(cut);
  }
}

nlohmann::json parse_with_positions(std::string_view text, JsonPositions& positions) {
  struct Frame {
    bool array = false;
    int index = 0;    // arrays: the next element
    std::string key;  // objects: the current member
    std::string path;
    std::unordered_map<std::string, std::size_t> keys;  // objects: each key's offset
  };
  std::vector<Frame> stack;
  std::size_t consumed = 0;
  const auto child_path = [&]() {
    const Frame& f = stack.back();
    if (f.array) return f.path + "[" + std::to_string(f.index) + "]";
    return f.path.empty() ? f.key : f.path + "." + f.key;
  };
  using Event = nlohmann::json::parse_event_t;
  const nlohmann::json::parser_callback_t callback = [&](int, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start: {
        std::string path;
        if (!stack.empty()) {
          path = child_path();
          if (stack.back().array) positions.record(path, consumed - 1);  // at the bracket
        }
        if (stack.size() >= kMaxJsonDepth)
          throw ParseFailure{
              consumed > 0 ? consumed - 1 : 0,
              "objects and arrays nested deeper than " + std::to_string(kMaxJsonDepth) + " levels"};
        stack.push_back(Frame{event == Event::array_start, 0, {}, path, {}});
        break;
      }
      case Event::object_end:
      case Event::array_end:
        stack.pop_back();
        if (!stack.empty() && stack.back().array) ++stack.back().index;
        break;
      case Event::key: {
        Frame& f = stack.back();
        f.key = parsed.get<std::string>();
        // The key's closing quote was just read: step back over the key to its opening quote
        // (exact unless the key has escapes).
        const std::size_t length = f.key.size() + 2;
        const std::size_t at = consumed >= length ? consumed - length : 0;
        if (const auto [it, fresh] = f.keys.emplace(f.key, at); !fresh)
          throw DuplicateKey{child_path(), at, it->second};
        positions.record(child_path(), at);
        break;
      }
      case Event::value:
        if (!stack.empty() && stack.back().array) {
          positions.record(child_path(), consumed);
          ++stack.back().index;
        }
        break;
    }
    return true;
  };
  const CountingIterator first(text.data(), text.data(), &consumed);
  const CountingIterator last(text.data() + text.size(), text.data(), &consumed);
  try {
    return nlohmann::json::parse(first, last, callback);
  } catch (const nlohmann::json::out_of_range& e) {
    // A number that overflows double: the parser has just read it and the character after
    // it (its lookahead); back up over that, then to the number's start.
    const std::string_view digits = "0123456789+-.eE";
    std::size_t at = std::min(consumed, text.size());
    if (at > 0 && digits.find(text[at - 1]) == std::string::npos) --at;
    while (at > 0 && digits.find(text[at - 1]) != std::string::npos)
      --at;
    const std::string what = e.what();
    const std::size_t tag = what.find("] ");
    throw ParseFailure{at, tag == std::string::npos ? what : what.substr(tag + 2)};
  }
}

}  // namespace dgtex::render::detail
