#include "geodesic/status.h"

#include <gtest/gtest.h>

namespace geodesic {
namespace {

TEST(Status, DefaultIsOk) {
  const Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kOk);
  EXPECT_EQ(s.ToString(), "OK");
}

TEST(Status, ToStringHasCodeFieldAndMessage) {
  EXPECT_EQ(InvalidArgumentError("q0[2]", "is NaN").ToString(), "INVALID_ARGUMENT: q0[2]: is NaN");
  EXPECT_EQ(InternalError("bug").ToString(), "INTERNAL: bug");
}

TEST(Status, CodeNamesAreDistinct) {
  const StatusCode codes[] = {StatusCode::kOk,
                              StatusCode::kInvalidArgument,
                              StatusCode::kFailedPrecondition,
                              StatusCode::kOutOfRange,
                              StatusCode::kResourceExhausted,
                              StatusCode::kCancelled,
                              StatusCode::kDeadlineExceeded,
                              StatusCode::kInternal};
  for (StatusCode a : codes) {
    for (StatusCode b : codes) {
      if (a != b) {
        EXPECT_STRNE(StatusCodeName(a), StatusCodeName(b));
      }
    }
  }
  EXPECT_STREQ(StatusCodeName(StatusCode::kFailedPrecondition), "FAILED_PRECONDITION");
}

TEST(Status, WithFieldPrefix) {
  EXPECT_EQ(InvalidArgumentError("q0", "x").WithFieldPrefix("request").field(), "request.q0");
  EXPECT_EQ(InvalidArgumentError("[2].node", "x").WithFieldPrefix("vias").field(), "vias[2].node");
  EXPECT_EQ(InvalidArgumentError("", "x").WithFieldPrefix("request").field(), "request");
  EXPECT_TRUE(OkStatus().WithFieldPrefix("request").field().empty());
  const Status s = OutOfRangeError("q", "m").WithFieldPrefix("p");
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_EQ(s.message(), "m");
}

Status FailsWhen(bool fail) {
  GEODESIC_RETURN_IF_ERROR(fail ? InvalidArgumentError("f", "failed") : OkStatus());
  return OutOfRangeError("after", "reached the end");
}

TEST(Status, ReturnIfErrorPropagates) {
  EXPECT_EQ(FailsWhen(true).field(), "f");
  EXPECT_EQ(FailsWhen(false).field(), "after");
}

TEST(StatusOr, HoldsValueOrError) {
  StatusOr<int> v = 3;
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(*v, 3);
  EXPECT_TRUE(v.status().ok());
  StatusOr<int> e = InvalidArgumentError("x", "bad");
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.status().field(), "x");
}

}  // namespace
}  // namespace geodesic
