// Text helpers shared by the page and its SVG plots.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace cranio::report_detail {

std::string html_escape(const std::string& text);  // & < > " '
std::string base64(const std::uint8_t* bytes, std::size_t size);
std::string base64_decode(const std::string& text);  // skips characters outside the alphabet
// Shortest faithful form for SVG coordinates and labels ("12.5", "-3").
std::string svg_number(double x, int digits = 4);
std::string css_rgb(const Eigen::Vector3d& rgb);  // "rgb(12,200,3)" from [0, 1]

}  // namespace cranio::report_detail
