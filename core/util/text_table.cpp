#include "core/util/text_table.h"

#include <algorithm>

namespace skipframe {
namespace {

// A literal '|' would end a Markdown cell.
std::string escape_markdown(const std::string& cell) {
  std::string escaped;
  for (char c : cell) {
    if (c == '|') escaped += '\\';
    escaped += c;
  }
  return escaped;
}

std::string pad(const std::string& cell, std::size_t width, ColumnAlign align) {
  const std::size_t fill = width - std::min(width, display_width(cell));
  return align == ColumnAlign::Right ? std::string(fill, ' ') + cell : cell + std::string(fill, ' ');
}

}  // namespace

std::size_t display_width(const std::string& utf8) {
  std::size_t width = 0;
  for (unsigned char c : utf8) {
    if ((c & 0xC0) != 0x80) ++width;  // count lead bytes, skip continuation bytes
  }
  return width;
}

std::string format_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                         const std::vector<ColumnAlign>& align, TableStyle style) {
  const bool markdown = style == TableStyle::Markdown;
  const std::size_t columns = header.size();
  const auto alignment = [&](std::size_t column) { return column < align.size() ? align[column] : ColumnAlign::Left; };
  const auto cell_text = [&](const std::string& cell) { return markdown ? escape_markdown(cell) : cell; };

  // A Markdown separator needs at least three dashes (plus a colon) to be recognised.
  std::vector<std::size_t> widths(columns, markdown ? 3 : 1);
  for (std::size_t c = 0; c < columns; ++c) widths[c] = std::max(widths[c], display_width(cell_text(header[c])));
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < columns && c < row.size(); ++c) {
      widths[c] = std::max(widths[c], display_width(cell_text(row[c])));
    }
  }

  std::string out;
  const auto add_line = [&](const std::vector<std::string>& cells) {
    std::string line = markdown ? "| " : "";
    for (std::size_t c = 0; c < columns; ++c) {
      const std::string cell = c < cells.size() ? cell_text(cells[c]) : std::string();
      line += pad(cell, widths[c], alignment(c));
      if (c + 1 < columns) line += markdown ? " | " : "  ";
    }
    line += markdown ? " |" : "";
    if (!markdown) line.erase(line.find_last_not_of(' ') + 1);
    out += line + "\n";
  };
  add_line(header);
  std::string rule = markdown ? "|" : "";
  for (std::size_t c = 0; c < columns; ++c) {
    if (markdown) {
      const bool right = alignment(c) == ColumnAlign::Right;
      rule += (right ? " " : " :") + std::string(widths[c] - 1, '-') + (right ? ": |" : " |");
    } else {
      rule += std::string(widths[c], '-') + (c + 1 < columns ? "  " : "");
    }
  }
  out += rule + "\n";
  for (const auto& row : rows) add_line(row);
  return out;
}

}  // namespace skipframe
