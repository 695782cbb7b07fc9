#include "server/api/map_messages.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "common/rpc/proto_convert.h"

namespace save::planner {
using rpc::FromProto;
using rpc::ToProto;

void ToProto(const ObjectRecord& r, v1::ObjectInfo* info) {
  info->set_instance_id(r.instance_id);
  info->set_class_name(r.class_name);
  ToProto(r.box_min, info->mutable_box()->mutable_min());
  ToProto(r.box_max, info->mutable_box()->mutable_max());
  ToProto(r.Centroid(), info->mutable_centroid());
  info->set_occupied_voxels(r.occupied_voxels);
  info->set_captures_seen(r.captures_seen);
  info->set_first_seen_s(r.first_seen_s);
  info->set_last_seen_s(r.last_seen_s);
  info->set_state(v1::OBJECT_STATE_UNPROCESSED);
  info->set_points_seen(r.point_count);
}

v1::SemanticLayer ToSemanticLayer(const SemanticMap& map) {
  v1::SemanticLayer layer;
  layer.set_resolution_m(map.resolution());
  layer.set_scans_integrated(map.scans_integrated());
  // By ascending key, whatever order the map's table holds them in: the same map gives the
  // same bytes, so an export, resumed and exported again, is the export.
  std::vector<uint64_t> keys;
  keys.reserve(map.labels().size());
  for (const auto& [packed, votes] : map.labels()) keys.push_back(packed);
  std::sort(keys.begin(), keys.end());
  for (const uint64_t packed : keys) {
    const LabelVotes& votes = map.labels().at(packed);
    const VoxelKey k = VoxelKey::Unpack(packed);
    v1::SemanticLayer::VoxelLabel* label = layer.add_voxels();
    label->set_key_x(k.x);
    label->set_key_y(k.y);
    label->set_key_z(k.z);
    label->set_total_hits(votes.total);
    if (!votes.hits.empty()) {
      for (const float v : votes.hits.lo) label->add_hit_box(v);
      for (const float v : votes.hits.hi) label->add_hit_box(v);
    }
    for (int i = 0; i < LabelVotes::kSlots; ++i) {
      if (votes.counts[i] == 0) continue;
      v1::SemanticLayer::Vote* vote = label->add_votes();
      vote->set_instance_id(votes.ids[i]);
      vote->set_hits(votes.counts[i]);
    }
  }
  for (const auto& [id, record] : map.objects()) {
    v1::SemanticLayer::ObjectRecord* out = layer.add_objects();
    ToProto(record, out->mutable_info());
    ToProto(record.point_sum, out->mutable_point_sum());
  }
  return layer;
}

bool RestoreSemanticLayer(const v1::SemanticLayer& layer, SemanticMap* map, std::string* error) {
  if (std::abs(layer.resolution_m() - map->resolution()) > 1e-9) {
    *error = "its resolution is " + std::to_string(layer.resolution_m()) + " m, the session's " +
             std::to_string(map->resolution()) + " m";
    return false;
  }
  for (const auto& label : layer.voxels()) {
    if (label.key_x() > 65535 || label.key_y() > 65535 || label.key_z() > 65535 || label.votes_size() > LabelVotes::kSlots) {
      *error = "a voxel label has a key beyond 65535 or more than 4 votes";
      return false;
    }
    LabelVotes votes;
    for (int i = 0; i < label.votes_size(); ++i) {
      votes.ids[i] = label.votes(i).instance_id();
      votes.counts[i] = label.votes(i).hits();
    }
    votes.total = label.total_hits();
    if (!label.hit_box().empty()) {
      const VoxelKey k{static_cast<uint16_t>(label.key_x()), static_cast<uint16_t>(label.key_y()),
                       static_cast<uint16_t>(label.key_z())};
      const double centre[3] = {map->keys().ToCoord(k.x), map->keys().ToCoord(k.y), map->keys().ToCoord(k.z)};
      // Inside the voxel, within a micrometre: a point on a face belongs to one of the two.
      const double reach = 0.5 * map->resolution() + 1e-6;
      bool valid = label.hit_box_size() == 6;
      for (int a = 0; valid && a < 3; ++a) {
        const float lo = label.hit_box(a), hi = label.hit_box(3 + a);
        valid = std::isfinite(lo) && std::isfinite(hi) && lo <= hi && lo >= centre[a] - reach && hi <= centre[a] + reach;
        votes.hits.lo[a] = lo;
        votes.hits.hi[a] = hi;
      }
      if (!valid) {
        *error = "a voxel label's hit_box must hold 6 finite values, min x, y, z then max x, y, z, inside its voxel";
        return false;
      }
    }
    map->RestoreVotes({static_cast<uint16_t>(label.key_x()), static_cast<uint16_t>(label.key_y()),
                       static_cast<uint16_t>(label.key_z())},
                      votes);
  }
  std::set<uint32_t> ids;
  for (int i = 0; i < layer.objects_size(); ++i) {
    const v1::ObjectInfo& info = layer.objects(i).info();
    const v1::Vec3& sum = layer.objects(i).point_sum();
    const std::string which = "objects[" + std::to_string(i) + "]";
    if (info.instance_id() == 0 || !ids.insert(info.instance_id()).second) {
      *error = which + ": instance ids must be >= 1 and unique";
      return false;
    }
    if (info.class_name().empty() || info.class_name().size() > 64) {
      *error = which + ": the class name must have 1-64 characters";
      return false;
    }
    for (const double v : {sum.x(), sum.y(), sum.z(), info.first_seen_s(), info.last_seen_s()}) {
      if (!std::isfinite(v)) {
        *error = which + ": point_sum and the seen times must be finite";
        return false;
      }
    }
  }
  for (const auto& object : layer.objects()) {
    const v1::ObjectInfo& info = object.info();
    ObjectRecord r;
    r.instance_id = info.instance_id();
    r.class_name = info.class_name();
    r.point_sum = FromProto(object.point_sum());
    r.point_count = info.points_seen();
    r.captures_seen = info.captures_seen();
    r.first_seen_s = info.first_seen_s();
    r.last_seen_s = info.last_seen_s();
    map->RestoreObject(r);
  }
  map->FinishRestore(layer.scans_integrated());
  return true;
}

}  // namespace save::planner
