#pragma once
// Tables of text with aligned columns, for a terminal or as a Markdown (GitHub) pipe table that
// also reads well as plain text.
#include <string>
#include <vector>

namespace skipframe {

enum class ColumnAlign { Left, Right };
enum class TableStyle { Plain, Markdown };

// `align` has one entry per column (missing entries mean Left). Every row has header.size()
// cells. Widths count UTF-8 code points, so "±" takes one column.
std::string format_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                         const std::vector<ColumnAlign>& align, TableStyle style);

// Columns a UTF-8 string takes in a monospaced terminal (one per code point).
std::size_t display_width(const std::string& utf8);

}  // namespace skipframe
