#include "omninav/core/enum_names.h"

namespace omninav {

template <>
const EnumNames<PoseSource>& NamesOf() {
  static const EnumNames<PoseSource> names{{PoseSource::kTruth, "truth"},
                                           {PoseSource::kOdometry, "odometry"},
                                           {PoseSource::kEgomotion, "egomotion"},
                                           {PoseSource::kSlam, "slam"}};
  return names;
}

template <>
const EnumNames<VisibilityMode>& NamesOf() {
  static const EnumNames<VisibilityMode> names{{VisibilityMode::kOff, "off"},
                                               {VisibilityMode::kRay, "ray"},
                                               {VisibilityMode::kCell, "cell"}};
  return names;
}

template <>
const EnumNames<RouteUse>& NamesOf() {
  static const EnumNames<RouteUse> names{
      {RouteUse::kOff, "off"}, {RouteUse::kAlways, "always"}, {RouteUse::kWhenStuck, "when_stuck"}};
  return names;
}

template <>
const EnumNames<MatcherKind>& NamesOf() {
  static const EnumNames<MatcherKind> names{{MatcherKind::kSgbm, "sgbm"}, {MatcherKind::kBm, "bm"}};
  return names;
}

template <>
const EnumNames<egomotion::Method>& NamesOf() {
  using egomotion::Method;
  static const EnumNames<Method> names{
      {Method::kFeatures, "features"}, {Method::kIcp, "icp"}, {Method::kHybrid, "hybrid"}};
  return names;
}

template <>
const EnumNames<egomotion::OdometryUse>& NamesOf() {
  using egomotion::OdometryUse;
  static const EnumNames<OdometryUse> names{{OdometryUse::kNone, "none"},
                                            {OdometryUse::kFuse, "fuse"},
                                            {OdometryUse::kFill, "fill"},
                                            {OdometryUse::kAuto, "auto"}};
  return names;
}

template <>
const EnumNames<StereoInput>& NamesOf() {
  static const EnumNames<StereoInput> names{{StereoInput::kDisparity, "disparity"},
                                            {StereoInput::kImages, "images"}};
  return names;
}

}  // namespace omninav
