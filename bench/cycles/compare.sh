#!/usr/bin/env bash
# Mien against Blender's Cycles on one frame (docs/BENCHMARKS.md, "Against Blender's Cycles").
#
#   bench/cycles/compare.sh cycles OUT       # both renderers: a ladder of sample counts, RMSE
#                                            # against each one's own reference, time to match
#   bench/cycles/compare.sh film-noise OUT   # Mien's film preset: noise of a crop at the
#                                            # 1920x1080 frame's pixel size in the SDR view
#
# Settings (environment): SCRIPT, FRAME, RES, THREADS, LADDER, REFERENCE, MIEN, BLENDER.
# Needs a built mien (make build), OpenImageIO's oiiotool, and for `cycles` Blender 3.4
# (Debian's `blender`; optional, not installed by cmake/install-deps.sh).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/../.." && pwd)
MIEN=${MIEN:-$ROOT/build/mien/mien}
BLENDER=${BLENDER:-blender}
CONFIG=$ROOT/looks/config.ocio
SCRIPT=${SCRIPT:-$ROOT/scenes/emotions/happiness.script}
FRAME=${FRAME:-12}
RES=${RES:-480x270}
THREADS=${THREADS:-2}
LADDER=${LADDER:-4 8 16 32 64}
REFERENCE=${REFERENCE:-256}

usage() { echo "usage: $0 cycles|film-noise OUT" >&2; exit 2; }
[ $# -eq 2 ] || usage
MODE=$1
OUT=$(mkdir -p "$2" && cd "$2" && pwd)
SHOT=$(basename "$SCRIPT" .script)
FRAME_NAME=$(printf '%s.%04d' "$SHOT" "$FRAME")

# Renders FRAME with mien at $1 samples into $2 (extra mien render options after), and prints
# the frame's wall seconds (mien's own figure) and CPU seconds (the process's user + system
# time between its frame_started and frame_finished events, from /proc).
mien_frame() {
  local samples=$1 dir=$2
  shift 2
  local fifo
  fifo=$(mktemp -u "$OUT/.progress.XXXXXX")
  mkfifo "$fifo"
  "$MIEN" render "$SCRIPT" -o "$dir" --preset film --resolution "$RES" --samples "$samples" --frames "$FRAME-$FRAME" \
    --threads "$THREADS" --force --progress json "$@" 2>"$fifo" &
  local pid=$! line ticks start=0 finish=0 wall=0
  while IFS= read -r line; do
    ticks=$(awk '{print $14 + $15}' "/proc/$pid/stat" 2>/dev/null || echo 0)
    case $line in
      *'"event":"frame_started"'*) start=$ticks ;;
      *'"event":"frame_finished"'*) finish=$ticks; wall=$(grep -o '"seconds":[^,}]*' <<<"$line" | cut -d: -f2) ;;
      *'"event"'*) ;;
      *) echo "$line" >&2 ;;
    esac
  done <"$fifo"
  wait "$pid"
  rm -f "$fifo"
  echo "$wall $(awk -v a="$start" -v b="$finish" -v hz="$(getconf CLK_TCK)" 'BEGIN {print (b - a) / hz}')"
}

# Renders the exported frame with Cycles at $1 samples to $2 (Linear sRGB) and prints its
# render's wall and CPU seconds (Blender's own clock around bpy.ops.render.render).
cycles_frame() {
  local samples=$1 exr=$2
  "$BLENDER" -b --factory-startup --python-exit-code 1 --python "$ROOT/bench/cycles/cycles_render.py" -- \
    "$OUT/scene/$FRAME_NAME.scene.json" "$exr" --samples "$samples" --threads "$THREADS" --maps "$OUT/scene/maps" \
    --report "$exr.json" >"$exr.log" 2>&1 || { tail -20 "$exr.log" >&2; exit 1; }
  sed -E 's/.*"render_wall_s": ([0-9.e+-]+), "render_cpu_s": ([0-9.e+-]+).*/\1 \2/' "$exr.json"
}

# RMS error over R, G, B of two images (oiiotool --diff).
rmse() { oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --diff 2>&1 | awk '/RMS error/ {print $NF}' || true; }
# Mean over R, G, B.
mean_rgb() { oiiotool "$1" --ch R,G,B --printstats | awk '/Stats Avg/ {print ($3 + $4 + $5) / 3}'; }
# A beauty EXR over the frame's background layer (the environment as the camera sees it) through
# the ACES 1.0 SDR-video view, as a PNG or as a float image of code values 0-255.
beauty_over_background() {  # EXR BACKGROUND_EXR OUT [extra oiiotool ops]
  local exr=$1 bg=$2 out=$3
  shift 3
  oiiotool --colorconfig "$CONFIG" "$exr" --ch R,G,B "$bg" --ch background.R,background.G,background.B --chnames R,G,B \
    --add --ociodisplay sRGB "ACES 1.0 SDR-video" "$@" -o "$out"
}

# Time to reach each target relative RMSE on a ladder file (columns: samples wall cpu rmse rel),
# interpolated log-log between the neighbouring rungs (extrapolated from the last two outside
# them, marked "*"). Prints: target wall cpu.
time_to_reach() {  # LADDER_FILE TARGET
  awk -v target="$2" '
    { n++; w[n] = log($2); c[n] = log($3); e[n] = log($5) }
    END {
      lt = log(target); i = 1
      while (i < n - 1 && e[i + 1] > lt) i++
      f = (lt - e[i]) / (e[i + 1] - e[i])
      mark = (f < 0 || f > 1) ? "*" : ""
      printf "%.4g %.4g%s %.4g%s\n", target, exp(w[i] + f * (w[i + 1] - w[i])), mark, exp(c[i] + f * (c[i + 1] - c[i])), mark
    }' "$1"
}

cycles_mode() {
  command -v "$BLENDER" >/dev/null || { echo "$0: $BLENDER not found (Debian: apt-get install blender)" >&2; exit 2; }
  echo "# $(date -u +%FT%TZ) $(uname -n), load average $(cut -d' ' -f1-3 /proc/loadavg), $THREADS threads each" | tee "$OUT/machine.txt"
  "$MIEN" plan "$SCRIPT" -o "$OUT/plan" --preset film --resolution "$RES" >/dev/null
  "$MIEN" export "$OUT/plan" --frame "$FRAME" -o "$OUT/scene"
  # The colour maps in Blender's scene-linear space (Linear sRGB), converted by the same config.
  mkdir -p "$OUT/scene/maps"
  grep -o '"file": "[^"]*"' "$OUT/scene/$FRAME_NAME.scene.json" | cut -d'"' -f4 | sort -u | while read -r map; do
    [ -e "$OUT/scene/maps/$(basename "$map")" ] || oiiotool --colorconfig "$CONFIG" "$map" --tocolorspace "Linear sRGB" \
      -o "$OUT/scene/maps/$(basename "$map")"
  done
  mkdir -p "$OUT/mien" "$OUT/cycles"
  : >"$OUT/runs.tsv"
  # The two renderers alternate at each sample count, so the shared machine's load falls on both alike.
  # Both trace without denoising: the comparison is of the renderers' sampling.
  for n in $REFERENCE $LADDER; do
    read -r mw mc < <(mien_frame "$n" "$OUT/mien/$n" --no-denoise)
    read -r cw cc < <(cycles_frame "$n" "$OUT/cycles/$n.exr")
    printf 'mien\t%s\t%s\t%s\t%s\n' "$n" "$mw" "$mc" "$(cut -d' ' -f1 /proc/loadavg)" | tee -a "$OUT/runs.tsv"
    printf 'cycles\t%s\t%s\t%s\t%s\n' "$n" "$cw" "$cc" "$(cut -d' ' -f1 /proc/loadavg)" | tee -a "$OUT/runs.tsv"
    # Cycles' Linear sRGB in ACEScg, so that both errors are in the same units.
    oiiotool --colorconfig "$CONFIG" "$OUT/cycles/$n.exr" --iscolorspace "Linear sRGB" --tocolorspace ACEScg \
      -o "$OUT/cycles/$n.acescg.exr"
  done
  local mref=$OUT/mien/$REFERENCE/$FRAME_NAME.exr cref=$OUT/cycles/$REFERENCE.acescg.exr
  local mmean cmean
  mmean=$(mean_rgb "$mref")
  cmean=$(mean_rgb "$cref")
  echo "# reference means (ACEScg, R G B averaged over the frame): mien $mmean, cycles $cmean" | tee "$OUT/ladder.txt"
  : >"$OUT/mien.ladder" ; : >"$OUT/cycles.ladder"
  for n in $LADDER; do
    local m c
    m=$(rmse "$OUT/mien/$n/$FRAME_NAME.exr" "$mref")
    c=$(rmse "$OUT/cycles/$n.acescg.exr" "$cref")
    awk -v n="$n" -v r="$m" -v mean="$mmean" '$1 == "mien" && $2 == n {print n, $3, $4, r, r / mean}' "$OUT/runs.tsv" >>"$OUT/mien.ladder"
    awk -v n="$n" -v r="$c" -v mean="$cmean" '$1 == "cycles" && $2 == n {print n, $3, $4, r, r / mean}' "$OUT/runs.tsv" >>"$OUT/cycles.ladder"
  done
  { echo "# renderer samples wall_s cpu_s rmse relative_rmse"
    sed 's/^/mien /' "$OUT/mien.ladder"; sed 's/^/cycles /' "$OUT/cycles.ladder"
    echo "# time to each of Mien's relative RMSEs: target, mien wall cpu, cycles wall cpu (* extrapolated)"
    while read -r n mw mc r rel; do
      echo "$(time_to_reach "$OUT/mien.ladder" "$rel") | $(time_to_reach "$OUT/cycles.ladder" "$rel" | cut -d' ' -f2-)"
    done <"$OUT/mien.ladder"; } | tee -a "$OUT/ladder.txt"
  # Side by side at 16 samples for Mien and the Cycles rung nearest its relative RMSE, both
  # over Mien's background layer (the same environment through the same camera).
  local target nearest
  target=$(awk '$1 == 16 {print $5}' "$OUT/mien.ladder")
  nearest=$(awk -v t="$target" '{d = log($5 / t); d = d < 0 ? -d : d; if (!best || d < bd) {best = $1; bd = d}} END {print best}' "$OUT/cycles.ladder")
  beauty_over_background "$OUT/mien/16/$FRAME_NAME.exr" "$mref" "$OUT/side_mien.png"
  beauty_over_background "$OUT/cycles/$nearest.acescg.exr" "$mref" "$OUT/side_cycles.png"
  oiiotool "$OUT/side_mien.png" "$OUT/side_cycles.png" --mosaic 2x1 -o "$OUT/side_by_side.png"
  echo "side by side: mien 16 spp | cycles $nearest spp -> $OUT/side_by_side.png"
}

film_noise_mode() {
  # A centred crop of the 1920x1080 film frame, CROP pixels wide: 1920 / CROP times the focal
  # length on a CROP-wide 16:9 image keeps the film frame's pixel size (the same angle a pixel),
  # and as many times the f-stop keeps the aperture's diameter, so depth of field blurs by the
  # same pixels.
  local crop=${CROP:-240} scene=$OUT/crop.scene.json
  local k focal fstop
  k=$(awk -v c="$crop" 'BEGIN {print 1920 / c}')
  focal=$(awk -v k="$k" 'BEGIN {print 37.79 * k}')
  fstop=$(awk -v k="$k" 'BEGIN {print 5.6 * k}')
  sed -E -e "s/\"focal_length_mm\": *37.79/\"focal_length_mm\": $focal/" -e "s/\"f_stop\": *5.6/\"f_stop\": $fstop/" \
    "$ROOT/scenes/portrait.scene.json" >"$scene"
  grep -q "\"focal_length_mm\": $focal" "$scene" && grep -q "\"f_stop\": $fstop" "$scene" ||
    { echo "$0: the portrait scene's lens is no longer 37.79 mm at f/5.6" >&2; exit 1; }
  RES=${crop}x$((crop * 9 / 16))
  echo "# crop $RES of the 1920x1080 frame: ${focal} mm at f/${fstop}; $(date -u +%FT%TZ), load average $(cut -d' ' -f1-3 /proc/loadavg)" | tee "$OUT/film_machine.txt"
  : >"$OUT/film_runs.tsv"
  for n in $REFERENCE $LADDER; do
    read -r w c < <(mien_frame "$n" "$OUT/film/$n" --scene "$scene")
    printf '%s\t%s\t%s\t%s\n' "$n" "$w" "$c" "$(cut -d' ' -f1 /proc/loadavg)" | tee -a "$OUT/film_runs.tsv"
    beauty_over_background "$OUT/film/$n/$FRAME_NAME.exr" "$OUT/film/$n/$FRAME_NAME.exr" "$OUT/film/$n.code.exr" \
      --mulc 255 -d float
  done
  beauty_over_background "$OUT/film/$REFERENCE/$FRAME_NAME.exr" "$OUT/film/$REFERENCE/$FRAME_NAME.exr" "$OUT/film_crop.png"
  echo "# samples, RMSE against $REFERENCE spp in SDR code values (0-255), and the 1/N model's noise at N:" | tee "$OUT/film_noise.txt"
  echo "# sigma_N = d * sqrt((1/N) / (1/N - 1/$REFERENCE)) (each render's samples are the reference's first N)" | tee -a "$OUT/film_noise.txt"
  for n in $LADDER; do
    local d
    d=$(rmse "$OUT/film/$n.code.exr" "$OUT/film/$REFERENCE.code.exr")
    awk -v n="$n" -v d="$d" -v ref="$REFERENCE" 'BEGIN {s = d * sqrt((1 / n) / (1 / n - 1 / ref)); printf "%d %.3f %.3f at %d spp: %.3f\n", n, d, s, ref, s * sqrt(n / ref)}' |
      tee -a "$OUT/film_noise.txt"
  done
}

case $MODE in
  cycles) cycles_mode ;;
  film-noise) film_noise_mode ;;
  *) usage ;;
esac
