#include "server/map/octree_io.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <sstream>

#include <octomap/OcTree.h>

namespace save::planner {
std::unique_ptr<octomap::OcTree> BuildOcTree(const SemanticMap& map) {
  auto tree = std::make_unique<octomap::OcTree>(map.resolution());
  const SensorModel& s = map.sensor();
  tree->setProbHit(s.prob_hit);
  tree->setProbMiss(s.prob_miss);
  tree->setClampingThresMin(s.clamp_min);
  tree->setClampingThresMax(s.clamp_max);
  tree->setOccupancyThres(s.occupied_threshold);
  map.store().ForEachKnown([&](const VoxelKey& k, float log_odds) {
    tree->setNodeValue(octomap::OcTreeKey(k.x, k.y, k.z), log_odds, /*lazy_eval=*/true);
  });
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

std::string ExportOctree(const SemanticMap& map, OctreeFormat format) {
  const auto tree = BuildOcTree(map);
  std::ostringstream out;
  if (format == OctreeFormat::kBinary) {
    tree->writeBinaryConst(out);
  } else {
    tree->write(out);
  }
  return out.str();
}

namespace {

constexpr std::string_view kBinaryMagic = "# Octomap OcTree binary file";
constexpr std::string_view kFullMagic = "# Octomap OcTree file";
constexpr size_t kMaxHeaderBytes = 4096;
constexpr int kTreeDepth = 16;
// octomap::OcTree's default clamping (0.1192 and 0.971 as log-odds, octomap::logodds'
// float rounding), the values its readBinary gives free and occupied leaves.
const float kBinaryFreeLogOdds = static_cast<float>(std::log(0.1192 / (1 - 0.1192)));
const float kBinaryOccupiedLogOdds = static_cast<float>(std::log(0.971 / (1 - 0.971)));

struct Header {
  bool binary = false;
  std::string id;
  double resolution_m = 0.0;
  uint64_t size = 0;
  bool has_size = false;
  size_t data_offset = 0;   // first byte after the "data" line
};

/* The header lines up to and including "data", as OctoMap's readers take them: comment
   lines start with '#', each other line is a keyword and a value. */
bool ParseHeader(std::string_view bytes, Header* header, std::string* error) {
  const auto first_line_is = [&](std::string_view magic) {
    return bytes.substr(0, magic.size()) == magic &&
           (bytes.size() == magic.size() || bytes[magic.size()] == '\n' || bytes[magic.size()] == '\r');
  };
  if (first_line_is(kBinaryMagic)) {
    header->binary = true;
  } else if (!first_line_is(kFullMagic)) {
    *error = "neither a .bt nor a .ot file (no OctoMap header)";
    return false;
  }
  bool has_res = false;
  size_t pos = bytes.find('\n');
  while (pos != std::string_view::npos && pos + 1 < bytes.size() && pos < kMaxHeaderBytes) {
    const size_t begin = pos + 1;
    const size_t end = bytes.find('\n', begin);
    std::string_view line = bytes.substr(begin, (end == std::string_view::npos ? bytes.size() : end) - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end;
    if (line.empty() || line.front() == '#') continue;
    const size_t space = line.find(' ');
    const std::string_view key = line.substr(0, space);
    const std::string value(space == std::string_view::npos ? std::string_view() : line.substr(space + 1));
    if (key == "data") {
      if (end == std::string_view::npos) break;
      header->data_offset = end + 1;
      if (header->id.empty()) header->id = "OcTree";   // .bt files of old OctoMap versions name no type
      if (!has_res || !header->has_size) {
        *error = std::string("the header has no '") + (has_res ? "size" : "res") + "' line";
        return false;
      }
      if (header->id != "OcTree") {
        *error = "the file holds a '" + header->id.substr(0, 64) + "', not an OcTree";
        return false;
      }
      return true;
    }
    char* parsed_end = nullptr;
    if (key == "id") {
      header->id = value;
    } else if (key == "res") {
      header->resolution_m = std::strtod(value.c_str(), &parsed_end);
      if (value.empty() || *parsed_end != '\0' || !std::isfinite(header->resolution_m) || header->resolution_m <= 0) {
        *error = "the header's 'res' is not a positive number";
        return false;
      }
      has_res = true;
    } else if (key == "size") {
      header->size = std::strtoull(value.c_str(), &parsed_end, 10);
      if (value.empty() || value[0] == '-' || *parsed_end != '\0') {
        *error = "the header's 'size' is not a node count";
        return false;
      }
      header->has_size = true;
    }
    // Other keywords are skipped, as OctoMap's reader skips them.
  }
  *error = "the header has no 'data' line within its first " + std::to_string(kMaxHeaderBytes) + " bytes";
  return false;
}

/* A node whose children are being read: its cube's smallest key and its depth. */
struct OpenNode {
  uint16_t x, y, z;
  uint8_t depth;
  uint8_t next_child = 0;
  uint16_t child_codes = 0;   // .bt: 2 bits per child; .ot: bit i = child i exists
};

uint16_t ChildOffset(int depth_of_child) { return static_cast<uint16_t>(1u << (kTreeDepth - depth_of_child)); }

}  // namespace

namespace {

using LeafVisitor = std::function<bool(const OctreeLeaf& leaf, std::string* error)>;

/* Walks the nodes of a .bt or .ot file and hands each leaf to `visit` in the file's
   (depth-first) order; `visit` may stop the walk with an error of its own. */
bool WalkOctree(std::string_view bytes, Header* header_out, const LeafVisitor& visit, std::string* error) {
  Header header;
  if (!ParseHeader(bytes, &header, error)) return false;
  *header_out = header;
  size_t at = header.data_offset;
  const auto where = [&] { return " at byte " + std::to_string(at); };
  uint64_t nodes = 0;
  const auto add_leaf = [&](uint16_t x, uint16_t y, uint16_t z, int depth, float log_odds) {
    return visit(OctreeLeaf{{x, y, z}, static_cast<uint8_t>(depth), log_odds}, error);
  };
  // Reads one node's own bytes: .bt two bytes of child codes; .ot its float value and a
  // byte of child flags.
  const auto read_node = [&](OpenNode* node, float* value) {
    const size_t need = header.binary ? 2 : 5;
    if (bytes.size() - at < need) {
      *error = "the data ends inside node " + std::to_string(nodes + 1) + where();
      return false;
    }
    if (header.binary) {
      node->child_codes = static_cast<uint16_t>(static_cast<uint8_t>(bytes[at]) | (static_cast<uint8_t>(bytes[at + 1]) << 8));
    } else {
      std::memcpy(value, bytes.data() + at, sizeof(float));
      if (!std::isfinite(*value)) {
        *error = "node " + std::to_string(nodes + 1) + " has a log-odds that is not finite" + where();
        return false;
      }
      node->child_codes = static_cast<uint8_t>(bytes[at + 4]);
    }
    at += need;
    ++nodes;
    return true;
  };

  // OctoMap's readers read a root when the header counts nodes, and nothing otherwise.
  if (header.size > 0) {
    // The explicit stack holds at most one open node per level: depth-first, as written.
    std::vector<OpenNode> stack;
    stack.reserve(kTreeDepth + 1);
    OpenNode root{0, 0, 0, 0};
    float value = 0.0f;
    if (!read_node(&root, &value)) return false;
    if (!header.binary && root.child_codes == 0) {
      if (!add_leaf(0, 0, 0, 0, value)) return false;
    } else {
      stack.push_back(root);
    }
    while (!stack.empty()) {
      OpenNode& node = stack.back();
      if (node.next_child == 8) {
        stack.pop_back();
        continue;
      }
      const int i = node.next_child++;
      const int depth = node.depth + 1;
      const uint16_t offset = ChildOffset(depth);
      const uint16_t x = node.x + ((i & 1) ? offset : 0);
      const uint16_t y = node.y + ((i & 2) ? offset : 0);
      const uint16_t z = node.z + ((i & 4) ? offset : 0);
      OpenNode child{x, y, z, static_cast<uint8_t>(depth)};
      if (header.binary) {
        // Two bits per child: 00 none, 10 free leaf, 01 occupied leaf, 11 inner node (the
        // first bit is the lower one). Only inner nodes have bytes of their own.
        const int code = (node.child_codes >> (2 * i)) & 3;
        if (code == 0) continue;
        if (code != 3) {
          ++nodes;
          if (!add_leaf(x, y, z, depth, code == 1 ? kBinaryFreeLogOdds : kBinaryOccupiedLogOdds)) return false;
          continue;
        }
        if (!read_node(&child, &value)) return false;
      } else {
        if (!(node.child_codes & (1u << i))) continue;
        if (!read_node(&child, &value)) return false;
        if (child.child_codes == 0) {
          if (!add_leaf(x, y, z, depth, value)) return false;
          continue;
        }
      }
      if (depth == kTreeDepth) {
        *error = "node " + std::to_string(nodes) + " has children below the tree's 16 levels" + where();
        return false;
      }
      stack.push_back(child);
    }
  }
  if (at != bytes.size()) {
    *error = std::to_string(bytes.size() - at) + " bytes follow the tree's last node" + where();
    return false;
  }
  if (header.size != nodes) {
    *error = "the header's 'size' says " + std::to_string(header.size) + " nodes, the data holds " + std::to_string(nodes);
    return false;
  }
  return true;
}

/* What a map's leaves expand to, counted as they come, stopping at the limits: voxels,
   and the 16^3 blocks of the voxel store they occupy. A leaf of 16 voxels per edge or more
   fills whole blocks of its own; smaller ones share blocks with their neighbours, and a
   block's leaves come one after another in the file's depth-first order (a block is a
   subtree), so counting changes of block counts every block once. */
class ExpansionCount {
 public:
  explicit ExpansionCount(const ImportLimits& limits) : limits_(limits) {}
  bool Add(const OctreeLeaf& leaf, std::string* error) {
    const int span_bits = kTreeDepth - leaf.depth;
    voxels_ += std::ldexp(1.0, 3 * span_bits);
    if (span_bits >= VoxelStore::kBlockBits) {
      blocks_ += std::ldexp(1.0, 3 * (span_bits - VoxelStore::kBlockBits));
    } else {
      const uint64_t block = (uint64_t{leaf.key.x} >> 4 << 32) | (uint64_t{leaf.key.y} >> 4 << 16) | (leaf.key.z >> 4);
      if (block != last_block_) ++blocks_;
      last_block_ = block;
    }
    if (voxels_ > limits_.max_voxels) {
      *error = "the map expands to more than " + std::to_string(static_cast<int64_t>(limits_.max_voxels)) + " voxels";
      return false;
    }
    if (bytes() > static_cast<double>(limits_.max_bytes)) {
      *error = "the map needs more than the " + std::to_string(limits_.max_bytes >> 20) + " MiB of voxel blocks " +
               "it may have";
      return false;
    }
    return true;
  }
  double voxels() const { return voxels_; }
  double bytes() const { return blocks_ * VoxelStore::kBytesPerBlock; }

 private:
  const ImportLimits limits_;
  double voxels_ = 0.0, blocks_ = 0.0;
  uint64_t last_block_ = ~uint64_t{0};
};

}  // namespace

bool ParseOctree(std::string_view bytes, double max_voxels, ParsedOctree* out, std::string* error) {
  ParsedOctree parsed;
  ImportLimits limits;
  limits.max_voxels = max_voxels;
  ExpansionCount count(limits);
  Header header;
  const bool ok = WalkOctree(
      bytes, &header,
      [&](const OctreeLeaf& leaf, std::string* e) {
        if (!count.Add(leaf, e)) return false;
        parsed.leaves.push_back(leaf);
        return true;
      },
      error);
  if (!ok) return false;
  parsed.resolution_m = header.resolution_m;
  parsed.voxels = count.voxels();
  *out = std::move(parsed);
  return true;
}

bool ImportOctree(std::string_view bytes, SemanticMap* map, std::string* error, const ImportLimits& limits) {
  // Twice through the file: first counting what it expands to, so that nothing is built
  // from a file that would exceed the limits, then building it. Neither pass keeps more
  // than the tree's 16 open nodes.
  ExpansionCount count(limits);
  Header header;
  if (!WalkOctree(bytes, &header, [&](const OctreeLeaf& leaf, std::string* e) { return count.Add(leaf, e); }, error)) {
    return false;
  }
  if (std::abs(header.resolution_m - map->resolution()) > 1e-9) {
    *error = "the map's resolution is " + std::to_string(header.resolution_m) + " m, the session's " +
             std::to_string(map->resolution()) + " m";
    return false;
  }
  return WalkOctree(
      bytes, &header,
      [&](const OctreeLeaf& leaf, std::string*) {
        const int span = 1 << (kTreeDepth - leaf.depth);
        for (int dz = 0; dz < span; ++dz) {
          for (int dy = 0; dy < span; ++dy) {
            for (int dx = 0; dx < span; ++dx) {
              map->RestoreVoxel({static_cast<uint16_t>(leaf.key.x + dx), static_cast<uint16_t>(leaf.key.y + dy),
                                 static_cast<uint16_t>(leaf.key.z + dz)},
                                leaf.log_odds);
            }
          }
        }
        return true;
      },
      error);
}

}  // namespace save::planner
