#include "cli/terminal.hpp"

#include <cstdlib>
#include <cstring>
#include <sstream>

#include <unistd.h>

namespace cfplan::cli {

Terminal detectTerminal() {
  Terminal t;
  t.tty = ::isatty(STDOUT_FILENO) == 1;
  const char* term = std::getenv("TERM");
  const bool dumb = term != nullptr && std::strcmp(term, "dumb") == 0;
  t.colour = t.tty && std::getenv("NO_COLOR") == nullptr && !dumb;
  return t;
}

std::string listLines(const std::string& label, const std::vector<std::string>& items, const Terminal& terminal, std::string_view noun,
                      std::string_view separator) {
  const std::string indent(label.size(), ' ');
  std::vector<std::string> lines;
  std::string line = label;
  bool empty_line = true;  // nothing but the label or the indent yet
  for (std::size_t i = 0; i < items.size(); ++i) {
    std::string item = items[i] + (i + 1 < items.size() ? std::string(separator) : std::string());
    // Trailing blanks of a separator are not counted against the width.
    const std::size_t visible = item.find_last_not_of(' ') == std::string::npos ? 0 : item.find_last_not_of(' ') + 1;
    if (!empty_line && line.size() + visible > kWrapChars) {
      while (!line.empty() && line.back() == ' ') line.pop_back();
      lines.push_back(line);
      line = indent;
    }
    if (indent.size() + item.size() > kMaxLineChars) item = item.substr(0, kMaxLineChars - indent.size() - 3) + "...";
    line += item;
    empty_line = false;
  }
  while (line.size() > label.size() && line.back() == ' ') line.pop_back();
  lines.push_back(line);
  if (terminal.tty && lines.size() > kMaxListLines) {
    lines.resize(kMaxListLines);
    lines.push_back(indent + "... " + std::to_string(items.size()) + " " + std::string(noun) + " in all, see --json");
  }
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) out += (i ? "\n" : "") + lines[i];
  return out;
}

std::string wrapText(const std::string& label, const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string w; in >> w;) words.push_back(w);
  if (label.size() >= 4) return listLines(label, words, Terminal{}, "words");
  // A short label: wrap as if it were 4 wide, then put the label back on the first line.
  const std::string wide(4, ' ');
  std::string out = listLines(wide, words, Terminal{}, "words");
  return label + out.substr(wide.size());
}

std::string paintStatus(std::string_view word, const Terminal& terminal) {
  if (!terminal.colour) return std::string(word);
  const char* code = nullptr;
  if (word == "feasible" || word == "satisfied" || word == "tracked" || word == "valid") code = "32";
  else if (word == "infeasible" || word == "violated" || word == "lost" || word == "crashed" || word == "error" || word == "invalid") code = "31";
  else if (word == "indeterminate") code = "33";
  if (code == nullptr) return std::string(word);
  return std::string("\033[") + code + "m" + std::string(word) + "\033[0m";
}

std::string stderrText(const std::string& message, std::string_view severity) {
  std::istringstream in(message);
  std::string line, out;
  bool any = false;
  while (std::getline(in, line)) {
    any = true;
    const bool placed = line.find(": error: ") != std::string::npos || line.find(": warning: ") != std::string::npos;
    const bool continuation = !line.empty() && (line[0] == ' ' || line[0] == '\t');
    out += (placed || continuation) ? line : "cfplan: " + std::string(severity) + ": " + line;
    out += "\n";
  }
  if (!any) out = "cfplan: " + std::string(severity) + ":\n";
  return out;
}

}  // namespace cfplan::cli
