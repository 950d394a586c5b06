#include "tools/launch/host_link.h"

#include <stdexcept>

namespace erc::launch::host_link {
namespace {

bool needs_escape(unsigned char c) { return c <= ' ' || c == '\\' || c == 0x7f; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string decode_word(const std::string& word) {
  if (word == "\\-") return "";
  std::string out;
  out.reserve(word.size());
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (word[i] != '\\') {
      out += word[i];
      continue;
    }
    const int hi = i + 3 < word.size() && word[i + 1] == 'x' ? hex_value(word[i + 2]) : -1;
    const int lo = hi >= 0 ? hex_value(word[i + 3]) : -1;
    if (lo < 0) throw std::invalid_argument("host link: bad escape in \"" + word.substr(0, 40) + "\"");
    out += static_cast<char>(hi * 16 + lo);
    i += 3;
  }
  return out;
}

}  // namespace

std::string encode(const Message& message) {
  static const char* kHex = "0123456789abcdef";
  std::string line;
  for (std::size_t w = 0; w < message.size(); ++w) {
    if (w > 0) line += ' ';
    const std::string& word = message[w];
    if (word.empty()) line += "\\-";
    for (const char ch : word) {
      const auto c = static_cast<unsigned char>(ch);
      if (!needs_escape(c)) {
        line += ch;
        continue;
      }
      line += "\\x";
      line += kHex[c >> 4];
      line += kHex[c & 15];
    }
  }
  return line + '\n';
}

std::vector<Message> take_messages(std::string& buffer) {
  std::vector<Message> messages;
  std::size_t start = 0;
  for (std::size_t end; (end = buffer.find('\n', start)) != std::string::npos; start = end + 1) {
    Message m;
    std::size_t w = start;
    while (w < end) {
      std::size_t space = buffer.find(' ', w);
      if (space == std::string::npos || space > end) space = end;
      m.push_back(decode_word(buffer.substr(w, space - w)));
      w = space + 1;
    }
    messages.push_back(std::move(m));
  }
  buffer.erase(0, start);
  return messages;
}

}  // namespace erc::launch::host_link
