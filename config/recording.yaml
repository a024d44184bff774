# antiswing-record (docs/recording.md): recorder and live view. Units: SI.
rate_hz: 500                 # Hz, loop rate: samples are taken and stamped (log time) per tick
chunk_period_s: 0.5          # s, an open chunk is written at least this often (a kill loses at most this much)
chunk_size_kib: 512          # KiB, a chunk is written when its records reach this size
compression: zstd            # zstd | lz4 | none
reader_depth: 64             # samples of history per topic reader
fsync: false                 # fdatasync after every chunk (power-loss safety)
view_port: 8765              # TCP port of the live view on 127.0.0.1 (0: any free port)
view_client_publish: false   # live view accepts client publishes on sim/command
