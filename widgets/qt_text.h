#pragma once
// Names from the core's tables (std::string_view, UTF-8) as Qt shows them.

#include <QString>

#include <string_view>

namespace parallax::widgets {

inline QString qText(std::string_view text) { return QString::fromUtf8(text.data(), static_cast<qsizetype>(text.size())); }

}  // namespace parallax::widgets
