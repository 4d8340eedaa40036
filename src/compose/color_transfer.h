// Colour transfer (Reinhard, Ashikhmin, Gooch, Shirley 2001), as the paper's §5 applies it
// to match a target painting's palette.
#pragma once
#include <array>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "core/keys.h"

namespace panomap {

enum class TransferSpace { lab, rgb };  // l-alpha-beta as Reinhard did, or RGB as the paper did

// Per-channel statistics in the chosen space (for tests and --stats).
struct ChannelStats {
  std::array<double, 3> mean{}, sigma{};
};
ChannelStats channel_stats(const std::vector<std::array<float, 3>>& px);

// The source's pixels in the transfer space, before clamping back to RGB.
std::vector<std::array<float, 3>> to_space(const Image<Rgba8>& img, TransferSpace space);
std::vector<std::array<float, 3>> transfer_unclamped(const Image<Rgba8>& source,
                                                     const Image<Rgba8>& target,
                                                     TransferSpace space);
// Maps an image's colours by matching `from` statistics to `to` in the space; alpha kept.
Image<Rgba8> apply_transfer(const Image<Rgba8>& img, const ChannelStats& from,
                            const ChannelStats& to, TransferSpace space);
Image<Rgba8> color_transfer(const Image<Rgba8>& source, const Image<Rgba8>& target,
                            TransferSpace space);

// Scene keys of the colour transfer (transfer.*).
void declare_transfer_keys(Keys& keys, TransferSpace& space, std::string& target);

}  // namespace panomap
