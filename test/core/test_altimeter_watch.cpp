// AltimeterWatch: a second of readings out of the gate is a disagreement, a spike is not.
#include <gtest/gtest.h>

#include <cmath>

#include "beacon_landing/core/altimeter_watch.hpp"

using namespace beacon_landing;

namespace {
constexpr double kSigmaM = 0.1;  // gate: 5 sigma + 1 m = 1.5 m
}  // namespace

TEST(AltimeterWatch, ReadingsWithinTheGateAgree) {
  AltimeterWatch watch;
  for (int i = 0; i < 3 * AltimeterWatch::kWindow; ++i) watch.add(i % 2 ? 1.4 : -1.4, kSigmaM);
  EXPECT_EQ(watch.persistentDisagreement(), 0.0);
}

TEST(AltimeterWatch, OutliersNowAndThenAreTheSensors) {
  AltimeterWatch watch;
  // One reading in ten 30 m off, as the faults scenario's altimeter outliers.
  for (int i = 0; i < 4 * AltimeterWatch::kWindow; ++i) watch.add(i % 10 == 0 ? 30.0 : 0.05, kSigmaM);
  EXPECT_EQ(watch.persistentDisagreement(), 0.0);
}

TEST(AltimeterWatch, ASecondOfReadingsOffByTheSameAmountIsTheDisagreement) {
  AltimeterWatch watch;
  for (int i = 0; i < AltimeterWatch::kWindow - 1; ++i) watch.add(16.0, kSigmaM);
  EXPECT_EQ(watch.persistentDisagreement(), 0.0) << "not before a full window";
  watch.add(16.0, kSigmaM);
  EXPECT_DOUBLE_EQ(watch.persistentDisagreement(), 16.0);
  // Four in five off still is; the agreeing ones do not dilute the amount.
  for (int i = 0; i < AltimeterWatch::kWindow; ++i) watch.add(i % 5 == 0 ? 0.0 : -12.0, kSigmaM);
  EXPECT_DOUBLE_EQ(watch.persistentDisagreement(), -12.0);
  watch.reset();
  EXPECT_EQ(watch.persistentDisagreement(), 0.0);
}

TEST(AltimeterWatch, NonFiniteResidualsAreNotReadings) {
  AltimeterWatch watch;
  for (int i = 0; i < AltimeterWatch::kWindow; ++i) watch.add(std::nan(""), kSigmaM);
  EXPECT_EQ(watch.persistentDisagreement(), 0.0);
}
