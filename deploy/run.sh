#!/usr/bin/env bash
# The project's run command. Installs what is missing, builds, and flies a component graph
# with antiswing-launch (docs/usage.md, docs/graph.md).
#   deploy/run.sh sim [launch args]      simulator + the six components (deploy/graphs/sim.yaml): arms,
#                                         flies hover_push_wind for its duration, prints the flight's RMS table
#   deploy/run.sh hil [launch args]      the vehicle graph against the emulated hardware (deploy/graphs/hil.yaml)
#   deploy/run.sh vehicle [launch args]  the real vehicle (deploy/graphs/vehicle.yaml); checks its devices
#                                         first; does not arm by itself (antiswing arm, docs/usage.md)
# Every run: logs in runs/<graph>-<time>/logs/<component>.log, the recording in
# runs/<graph>-<time>/<graph>-<time>.mcap. Extra arguments go to antiswing-launch
# (e.g. --duration 30, --no-record, --scenario config/scenarios/gusts.yaml).
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-sim}"
shift || true
preset="${ANTISWING_PRESET:-default}"
bin="build/${preset}/bin"

# The value of `key:` in a flat or one-level-nested YAML file (first match), without comments/quotes.
yaml_value() {
  local file="$1" key="$2"
  sed -n "s/^[[:space:]]*${key}:[[:space:]]*//p" "$file" | head -n 1 | sed 's/[[:space:]]*#.*$//; s/^"\(.*\)"$/\1/'
}

# Refuses (one line, exit 2) when a device or file the vehicle graph needs is missing.
check_vehicle() {
  local graph="$1" cfg
  for cfg in $(sed -n 's/^[[:space:]]*config:[[:space:]]*//p' "$graph" | sed 's/[[:space:]]*#.*$//'); do
    [[ -f "$cfg" ]] || { echo "run: vehicle: missing config file $cfg (named by $graph)" >&2; exit 2; }
  done
  local swing="config/hw/swing_sensor.yaml" imu="config/hw/imu.yaml" mixer="config/hw/mixer.yaml" dev
  dev="$(yaml_value "$swing" device_path)"
  [[ -n "$dev" && -e "$dev" ]] || { echo "run: vehicle: missing the swing pot's evdev device ${dev:-<none>} ($swing: device_path)" >&2; exit 2; }
  local iio_dir="$(yaml_value "$imu" sysfs_root)" iio_dev="$(yaml_value "$imu" device)"
  if [[ -n "$iio_dev" ]]; then
    [[ -e "${iio_dir}/${iio_dev}" ]] || { echo "run: vehicle: missing the IMU's IIO device ${iio_dir}/${iio_dev} ($imu: sysfs_root, device)" >&2; exit 2; }
  else
    ls -d "${iio_dir}"/iio:device* >/dev/null 2>&1 || { echo "run: vehicle: no IIO device under ${iio_dir} ($imu: sysfs_root)" >&2; exit 2; }
  fi
  local pwm_root="$(yaml_value "$mixer" root)" pwm_chip="$(yaml_value "$mixer" chip)"
  [[ -d "${pwm_root}/pwmchip${pwm_chip}" ]] || { echo "run: vehicle: missing the ESCs' PWM chip ${pwm_root}/pwmchip${pwm_chip} ($mixer: pwm.root, pwm.chip)" >&2; exit 2; }
}

# Launches a graph; the launcher prints its plan, the components' logs, the flight's figures
# and where the logs and the recording are.
run_graph() {
  local graph="$1"
  shift
  local name
  name="$(basename "$graph" .yaml)-$(date +%Y%m%d-%H%M%S)"
  local run_dir="runs/${name}"
  echo "run: launching ${graph}; logs in ${run_dir}/logs, recording ${run_dir}/${name}.mcap"
  echo "run: watch it from another shell: ${bin}/antiswing safety | ${bin}/antiswing topic echo vehicle/state |"
  echo "run:   ${bin}/antiswing topic hz actuators/motors | ${bin}/antiswing view (Foxglove, docs/recording.md)"
  local cmd=("${bin}/antiswing-launch" "$graph" --run-dir "$run_dir" "$@")
  echo "run: ${cmd[*]}"
  local rc=0
  "${cmd[@]}" || rc=$?
  echo "run: logs in ${run_dir}/logs; plots: ${bin}/antiswing plot ${run_dir}/${name}.mcap"
  return "$rc"
}

case "$mode" in
  sim)
    ./deploy/setup.sh "$preset"
    run_graph deploy/graphs/sim.yaml --arm --scenario config/scenarios/hover_push_wind.yaml "$@"
    ;;
  hil)
    ./deploy/setup.sh "$preset"
    run_graph deploy/graphs/hil.yaml --arm "$@"
    ;;
  vehicle)
    check_vehicle deploy/graphs/vehicle.yaml
    ./deploy/setup.sh "$preset"
    run_graph deploy/graphs/vehicle.yaml "$@"
    ;;
  *)
    echo "usage: deploy/run.sh sim|hil|vehicle [antiswing-launch args]" >&2
    exit 2
    ;;
esac
