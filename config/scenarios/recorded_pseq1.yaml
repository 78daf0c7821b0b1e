# Replays the recorded ArduPlane landing pseq1 (data/real_landings, see its README): the straight
# final from about 245 m out, touchdown and rollout, with synthesised images and sensors.
name: recorded_pseq1
max_duration_s: 26               # the stop; the file goes on with taxiing off the line

site:
  runway_azimuth_deg: 107        # the recorded final's course

approach:
  mode: recorded                 # replay instead of the guidance law
  recorded_csv: ../../data/real_landings/pseq1_final_approach.csv   # relative to this file
  recorded_start_s: 739          # the end of the last turn
  airspeed_mps: 19               # the recording's speed at the start
