# Recorder (services/recorder): what to record and how it is stored. The DDS identity (domain, QoS
# file, participant profile) comes from the pad file given with --pad-config.
version: 1

record:
  pads: ["*"]                 # pad ids, or "*" for every pad of the airport (partition pad.*)
  topics: []                  # DDS topics to record; [] = every mmE-Loc topic
  # Messages are written in batched transactions; a process killed at any moment loses at most
  # the messages received since the last commit.
  commit_interval_ms: 100     # [ms] longest time between two commits (10..200)
  # Received samples waiting for the disk. Beyond this the recorder drops (and counts, in the
  # recording and in its health) instead of growing: the disk cannot keep up.
  queue_max_bytes: 268435456  # [B] 256 MiB
  synchronous: full           # full: a commit survives a power cut (fsync); normal: a process crash

split:
  max_file_bytes: 0           # [B] start a new numbered file beyond this; 0 = one file
  max_file_duration_s: 0      # [s] start a new file after this much receive time; 0 = unlimited
  disk_budget_bytes: 0        # [B] all files of one recording; oldest removed first; 0 = unlimited
