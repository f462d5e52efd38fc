#!/usr/bin/env bash
# Command-line behaviours that need a shell: pipes, signals, links, several files. One case per
# run: tests/cli_behaviour.sh RAYMARCH SOURCE_DIR WORK_DIR CASE (tests/CMakeLists.txt registers
# each case). A case prints what it checks and exits non-zero on the first failure.
set -u
R=$1
SRC=$2
WORK=$3/$4
CASE=$4
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
SCENE=$SRC/examples/mandelbulb.yaml  # 800 x 800
WIDE=$SRC/examples/menger.yaml       # 640 x 480
TINY=(--width 16 --height 16 --spp 1 --threads 1 -q)

fail() {
  echo "FAIL ($CASE): $*" >&2
  exit 1
}
# expect STATUS PATTERN COMMAND...: runs it, checks the exit status and that stderr+stdout match.
expect() {
  local status=$1 pattern=$2
  shift 2
  local out
  out=$("$@" 2>&1)
  local rc=$?
  [ "$rc" = "$status" ] || fail "expected exit status $status, got $rc: $* -> $out"
  if [ -n "$pattern" ]; then
    grep -Eq -- "$pattern" <<<"$out" || fail "output of '$*' does not match /$pattern/: $out"
  fi
}
# expect_text STATUS PATTERN COMMAND...: as expect, with the output's lines joined by spaces.
expect_text() {
  local status=$1 pattern=$2
  shift 2
  local out
  out=$("$@" 2>&1)
  local rc=$?
  out=$(tr '\n' ' ' <<<"$out")
  [ "$rc" = "$status" ] || fail "expected exit status $status, got $rc: $*"
  grep -Eq -- "$pattern" <<<"$out" || fail "output of '$*' does not match /$pattern/: $out"
}
json() {  # json FILE KEY: a number from a stats JSON file
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"
}
same_pixels() {  # same_pixels A.png B.png: the same image header and pixel data (text chunks aside)
  python3 - "$1" "$2" <<'PY'
import struct, sys, zlib
def image(path):
    data = open(path, "rb").read()
    chunks, at = [], 8
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        if kind in (b"IHDR", b"IDAT"):
            chunks.append((kind, data[at + 8:at + 8 + n]))
        at += 12 + n
    head = b"".join(c for k, c in chunks if k == b"IHDR")
    return head, zlib.decompress(b"".join(c for k, c in chunks if k == b"IDAT"))
sys.exit(0 if image(sys.argv[1]) == image(sys.argv[2]) else 1)
PY
}
no_temporaries() {
  if ls -a "$1" | grep -E '\.tmp$|^\.raymarch-' >/dev/null; then
    fail "temporary files left in $1: $(ls -a "$1")"
  fi
}

case $CASE in
set_values)
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o a.png --set camera.fov=30 \
    --set 'lights[0].intensity=2' --set 'camera.position=[0, -3, 1]' --stats-json a.json
  expect 1 "^--set camera.fov=abc: error: camera.fov: expected a number, got 'abc'" \
    "$R" render "$SCENE" "${TINY[@]}" -o b.png --set camera.fov=abc
  expect 1 "unknown key 'fvo' in camera" "$R" render "$SCENE" "${TINY[@]}" -o b.png --set camera.fvo=30
  expect 1 "lights has 2 items, so there is no lights\[7\]" \
    "$R" render "$SCENE" "${TINY[@]}" -o b.png --set 'lights[7].intensity=2'
  expect 2 "expected KEY=VALUE" "$R" render "$SCENE" "${TINY[@]}" -o b.png --set camera.fov
  # A value that starts with '[' is one argument (CLI11 would split it as a list).
  expect 1 "^--set \[0\]=\[0, 1, 2\]: error: '\[0\]' is not a key path" \
    "$R" render "$SCENE" "${TINY[@]}" -o b.png --set '[0]=[0, 1, 2]' 
  expect 1 "object.mandelbulb.power: expected a number from 2 to 64, got 99" \
    "$R" render "$SCENE" "${TINY[@]}" -o b.png --set object.mandelbulb.power=99
  # A value is held to a file's limits: an alias cycle (once a crash), an alias bomb (once
  # gigabytes), a second YAML document (once dropped without a word), a long list (once memory
  # as its length squared); a long value is named by its start.
  expect 1 "^--set a=&x \[1, \*x\]: error: the value nests lists and maps more than 256 levels deep" \
    "$R" validate "$SCENE" --set 'a=&x [1, *x]'
  expect 1 "uses a YAML alias inside the list or map it names" \
    "$R" validate "$SCENE" --set 'object=&a {union: [*a]}'
  expect 1 "^--set camera.fov=30.n---.nobject: \{box: \{\}\}: error: the value holds one YAML document" \
    "$R" validate "$SCENE" --set $'camera.fov=30\n---\nobject: {box: {}}'
  BOMB='[&a [x, x, x, x, x, x, x, x], &b [*a, *a, *a, *a, *a, *a, *a, *a], &c [*b, *b, *b, *b, *b, *b, *b, *b], &d [*c, *c, *c, *c, *c, *c, *c, *c], &e [*d, *d, *d, *d, *d, *d, *d, *d], &f [*e, *e, *e, *e, *e, *e, *e, *e], &g [*f, *f, *f, *f, *f, *f, *f, *f], [*g, *g, *g, *g, *g, *g, *g, *g]]'
  expect 1 "the value expands to more than 1,000,000 values" "$R" validate "$SCENE" --set "object=$BOMB"
  LONG=$(python3 -c "print('[' + ', '.join('0' for i in range(30000)) + ']')")
  expect 1 "^--set camera.position=\[0, 0, 0, .{30,50}\.\.\.: error: camera.position: expected a list of 3 numbers, got a list of 30000$" \
    "$R" validate "$SCENE" --set "camera.position=$LONG"
  # A section the edit made is the edit's fault; a scene that is not a map is the file's.
  printf 'object: {sphere: {}}\n' >nosection.yaml
  expect 1 "^--set a.b=1: error: unknown key 'a' in the scene" "$R" validate nosection.yaml --set a.b=1
  # A clash that an edit made (the scene has 'objects', the edit adds 'object'; a target beside a
  # direction) is the edit's fault; a key under a list item names the option too.
  M=$SRC/examples/menger.yaml
  expect 1 "^--set object.mandelbulb.power=9: error: the scene: give either 'object' or 'objects'" \
    "$R" validate "$M" --set object.mandelbulb.power=9
  printf 'camera: {position: [0, -3, 0], direction: [0, 1, 0]}\nobject: {sphere: {}}\n' >dir.yaml
  expect 1 "^--set camera.target=\[0, 0, 0\]: error: camera: give either 'target' or 'direction'" \
    "$R" validate dir.yaml --set 'camera.target=[0, 0, 0]'
  expect 1 "^--set objects\[0\].mengr.iterations=3: error: unknown key 'mengr' in objects\[0\]" \
    "$R" validate "$M" --set 'objects[0].mengr.iterations=3'
  printf '42\n' >scalar.yaml
  expect 1 "^scalar.yaml:1:1: error: the scene: expected a map of sections" \
    "$R" render scalar.yaml "${TINY[@]}" -o s.png
  # A side output naming a named pipe is written into, not replaced by a file.
  mkfifo stats.fifo
  (cat stats.fifo >from_fifo.json) &
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o p.png --stats-json stats.fifo
  wait
  [ -p stats.fifo ] || fail "--stats-json replaced the named pipe with a file"
  grep -q render_seconds from_fifo.json || fail "the statistics did not come through the pipe"
  ;;
shorthands)
  expect 1 "^--seed 0x10: error: render.seed: expected an integer, got '0x10'" \
    "$R" render "$SCENE" "${TINY[@]}" -o x.png --seed 0x10
  expect 1 "^--exposure 0: error: render.exposure: expected a number greater than 0 and at most 1e6, got 0$" \
    "$R" render "$SCENE" "${TINY[@]}" -o x.png --exposure 0
  expect 1 "render.exposure: expected a number, got 'nan'" "$R" render "$SCENE" "${TINY[@]}" -o x.png --exposure nan
  expect 1 "render.exposure: expected a number greater than 0 and at most 1e6, got 1e39" \
    "$R" render "$SCENE" "${TINY[@]}" -o x.png --exposure 1e39
  expect 1 "^--width 40000: error: render.width: expected an integer from 1 to 32768" \
    "$R" render "$SCENE" -q -o x.png --width 40000
  ;;
aspect_scale_preview)
  expect 0 "" "$R" render "$WIDE" -q --spp 1 -o w.png --width 64 --stats-json w.json
  [ "$(json w.json width)x$(json w.json height)" = 64x48 ] || fail "--width 64 of 640x480 gave $(json w.json width)x$(json w.json height)"
  expect 0 "" "$R" render "$WIDE" -q --spp 1 -o h.png --height 30 --stats-json h.json
  [ "$(json h.json width)x$(json h.json height)" = 40x30 ] || fail "--height 30 gave $(json h.json width)x$(json h.json height)"
  expect 0 "" "$R" render "$WIDE" -q --spp 1 -o s.png --scale 0.1 --stats-json s.json
  [ "$(json s.json width)x$(json s.json height)" = 64x48 ] || fail "--scale 0.1 gave $(json s.json width)x$(json s.json height)"
  expect 0 "" "$R" render "$SCENE" -q -o p.png --preview --scale 0.05 --stats-json p.json
  [ "$(json p.json spp)" = 1 ] || fail "--preview rendered $(json p.json spp) samples per pixel"
  # --preview alone: half the scene's size; a size given stays as given.
  expect 0 "" "$R" render "$WIDE" -q -o p.png --preview --set render.spp=1 --stats-json p.json
  [ "$(json p.json width)x$(json p.json height)" = 320x240 ] || fail "--preview of 640x480 gave $(json p.json width)x$(json p.json height)"
  expect 0 "" "$R" render "$WIDE" -q -o p.png --preview --width 64 --stats-json p.json
  [ "$(json p.json width)x$(json p.json height)" = 64x48 ] || fail "--preview --width 64 gave $(json p.json width)x$(json p.json height)"
  # The user's own values win over the preview preset, whichever comes first on the line, and
  # a shorthand over --set.
  expect 0 "" "$R" render "$SCENE" -q -o q.png --set render.spp=3 --preview --scale 0.05 --stats-json q.json
  [ "$(json q.json spp)" = 3 ] || fail "--preview overrode --set render.spp=3 ($(json q.json spp) spp)"
  expect 0 "" "$R" render "$SCENE" -q -o q.png --spp 2 --set render.spp=3 --preview --scale 0.05 --stats-json q.json
  [ "$(json q.json spp)" = 2 ] || fail "--set render.spp=3 overrode --spp 2 ($(json q.json spp) spp)"
  ;;
progress_json)
  expect 0 '^\{"fraction": 1\.0000, "elapsed": [0-9.]+, "eta": [0-9.]+, "pixels_per_second": [0-9.]+, "samples": 256\}$' \
    "$R" render "$SCENE" --width 16 --height 16 --spp 1 --threads 1 -o j.png --progress json
  ;;
stdin_stdout)
  "$R" render - "${TINY[@]}" -o - <"$SCENE" >out.png 2>err.txt || fail "render - -o - failed: $(cat err.txt)"
  [ "$(head -c 8 out.png | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] || fail "standard output is not a PNG"
  "$R" render "$SCENE" "${TINY[@]}" -o o.png --stats-json - >stats.json || fail "--stats-json - failed"
  python3 -c "import json; json.load(open('stats.json'))" || fail "--stats-json - is not JSON"
  expect 3 "both write to standard output" "$R" render "$SCENE" "${TINY[@]}" -o - --stats-json -
  expect 0 "<stdin>" sh -c "'$R' validate - < '$SCENE'; printf 'object: {sphere: {radius: -1}}\n' | '$R' validate - ; true"
  printf 'object: {sphere: {radius: -1}}\n' | "$R" validate - 2>err.txt
  [ $? = 1 ] || fail "validate - of a bad scene did not exit 1"
  grep -q "^<stdin>:1:27: error: object.sphere.radius" err.txt || fail "stdin error: $(cat err.txt)"
  ;;
output_conflicts)
  cp "$SCENE" scene.yaml && cp scene.yaml s.png && cp scene.yaml before.yaml
  expect 3 "cannot write 'scene.yaml' \(--stats-json\): it is the scene file" "$R" render scene.yaml "${TINY[@]}" --stats-json scene.yaml -o o.png
  cmp -s scene.yaml before.yaml || fail "the scene file was changed"
  [ ! -e o.png ] || fail "the image was written although an output clashed"
  expect 3 "it is also the file of --output 'out.png'" "$R" render scene.yaml "${TINY[@]}" -o out.png --show-splits out.png
  expect 3 "it is also the file of --output 'out.png'" "$R" render scene.yaml "${TINY[@]}" -o out.png --stats-json ./out.png
  expect 3 "it is the scene file 's.png'" "$R" render s.png "${TINY[@]}" -o s.png
  cmp -s s.png before.yaml || fail "the scene named s.png was overwritten"
  ln -s out.png link.png
  expect 3 "also the file of --output 'out.png'" "$R" render scene.yaml "${TINY[@]}" -o out.png --timeline link.png
  ln out.png hard.png 2>/dev/null || cp out.png hard.png
  ;;
output_directories)
  mkdir D
  expect 3 "^raymarch: cannot write 'D': it is a directory$" "$R" render "$SCENE" -q --width 2000 --spp 64 -o o.png --stats-json D
  expect 3 "cannot write 'D': it is a directory" "$R" render "$SCENE" -q --width 2000 --spp 64 -o o.png --tile-times D
  expect 3 "cannot write 'D': it is a directory" "$R" bench scaling --width 8 --height 8 --threads-max 1 --repeat 1 --strategies dynamic -q --csv D
  expect 3 "the directory 'nope' does not exist" "$R" render "$SCENE" "${TINY[@]}" -o nope/o.png
  [ ! -e o.png ] || fail "the image was written"
  no_temporaries .
  ls D | grep -q . && fail "something was written into D"
  ;;
long_names_and_links)
  name=$(printf 'n%.0s' $(seq 247)).png  # 251 bytes, 4 short of the limit
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o "$name"
  [ -s "$name" ] || fail "the 251-byte name was not written"
  ln -s real.png sym.png
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o sym.png
  [ -L sym.png ] && [ -s real.png ] || fail "writing through the link: $(ls -la)"
  # A stale temporary of a process of this host that no longer runs goes; one of another host
  # (or another PID namespace of this one: another container), whose process may be running,
  # stays: a farm writing into one shared directory loses nothing.
  tag="$(hostname | tr -c 'A-Za-z0-9.\n-' '_' | cut -c1-48)-$(stat -L -c %i /proc/self/ns/pid)"
  touch ".raymarch-$tag-999999999-0.tmp" .raymarch-otherhost-4026531836-1-0.tmp
  touch ".raymarch-$(hostname)-1-999999999-0.tmp"
  RAYMARCH_NO_TMPFILE=1 expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o again.png
  [ ! -e ".raymarch-$tag-999999999-0.tmp" ] || fail "the stale temporary was not removed: $(ls -a)"
  [ -e .raymarch-otherhost-4026531836-1-0.tmp ] || fail "another host's temporary was removed"
  [ -e ".raymarch-$(hostname)-1-999999999-0.tmp" ] || fail "another PID namespace's temporary was removed"
  rm .raymarch-otherhost-4026531836-1-0.tmp ".raymarch-$(hostname)-1-999999999-0.tmp"
  no_temporaries .
  ;;
signals)
  for sig in INT TERM; do
    "$R" render "$SCENE" -q --width 1500 --height 1500 --spp 16 --threads 2 -o big.exr --stats-json s.json &
    pid=$!
    sleep 1
    kill -$sig $pid
    wait $pid
    rc=$?
    want=$([ $sig = INT ] && echo 130 || echo 143)
    [ $rc = "$want" ] || fail "SIG$sig: exit status $rc, expected $want"
    [ -z "$(ls -A)" ] || fail "SIG$sig left files: $(ls -A)"
  done
  ;;
signals_while_writing)
  # The render of an almost empty scene is quick; writing its 4000 x 3000 EXR takes seconds, so the
  # signal arrives during the write: with an unnamed temporary and with a named one.
  printf 'object: {sphere: {radius: 0.001}, translate: [0, 100, 0]}\nlights: []\n' >../empty-$CASE.yaml
  for named in 0 1; do
    for sig in INT KILL; do
      RAYMARCH_NO_TMPFILE=$named "$R" render ../empty-$CASE.yaml -q --width 4000 --height 3000 -o big.exr &
      pid=$!
      # The signal goes once the program handles SIGINT (a background job starts with it ignored:
      # a fixed delay lost that race on a loaded machine), at the write where it begins within 3 s
      # of that (a file of the process in this directory: its temporary, named or not), else
      # during the render (a slow build).
      handled=0
      for _ in $(seq 2400); do
        cgt=$(awk '/^SigCgt/ {print $2}' /proc/$pid/status 2>/dev/null)
        [ -n "$cgt" ] || break
        if (( (0x$cgt & 2) != 0 )); then
          handled=$((handled + 1))
          [ $handled -gt 60 ] && break
          ls -l /proc/$pid/fd 2>/dev/null | grep -q -- "-> $PWD/" && break
        fi
        sleep 0.05
      done
      kill -$sig $pid
      wait $pid
      rc=$?
      if [ $sig = INT ]; then
        [ $rc = 130 ] || fail "SIGINT while writing (named temporary: $named): exit status $rc"
        [ -z "$(ls -A)" ] || fail "SIGINT while writing left files: $(ls -A)"
      elif [ $named = 0 ]; then
        [ -z "$(ls -A)" ] || fail "SIGKILL while writing to an unnamed temporary left files: $(ls -A)"
      else
        # A killed process cannot clean up; the next write into the directory does.
        expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o small.png
        [ "$(ls -A)" = small.png ] || fail "the next run did not remove the stale temporary: $(ls -A)"
        rm small.png
      fi
    done
  done
  ;;
full_disk)
  if [ ! -w /dev/full ]; then
    echo "skipped: no /dev/full here"
    exit 0
  fi
  out=$("$R" render "$SCENE" "${TINY[@]}" -o - 2>&1 >/dev/full)
  rc=$?
  [ $rc = 3 ] || fail "writing to a full device: exit status $rc ($out)"
  grep -q "No space left on device" <<<"$out" || fail "the message does not say why: $out"
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o ok.png --allow-non-finite
  ;;
disk_full_each_output)
  # Every output in turn on a full disk (a device node like /dev/full, made here so that nothing
  # of the machine's is at stake): a clear error, exit status 3, no temporary, and the device is
  # still a device.
  if ! mknod full c 1 7 2>/dev/null; then
    echo "skipped: making a device node needs root"
    exit 0
  fi
  for name in full.png full.exr full.json full.csv; do ln -s full "$name"; done
  O=$SRC/examples/mandelbulb_orbit.yaml
  for args in "-o full.png" "-o full.exr" "-o ok.png --stats-json full.json" \
    "-o ok.png --tile-times full.csv" "--frames 0-1 -o f%d.png --stats-json full.json" \
    "--frames 0-3 -o g%d.png --contact-sheet full.png"; do
    scene=$SCENE
    case $args in --frames*) scene=$O ;; esac
    # shellcheck disable=SC2086  # the options are a word list
    out=$("$R" render "$scene" "${TINY[@]}" $args 2>&1)
    rc=$?
    [ $rc = 3 ] || fail "$args on a full disk: exit status $rc ($out)"
    grep -Eq "No space left on device|needs a regular file" <<<"$out" || fail "$args: the message does not say why: $out"
    [ -c full ] || fail "$args: the device was replaced"
    no_temporaries .
  done
  ;;
signals_while_reading)
  # A signal while the scene is still being read (from a pipe that has not ended): the run stops
  # at once with 128 + the signal, says that nothing was written (SIGKILL cannot be caught), and
  # writes nothing. (A background job of a script starts with SIGINT ignored: the signal goes
  # once the program handles it.)
  for sig in INT TERM KILL; do
    mkfifo in.fifo
    (echo "object: {sphere: {}}"; sleep 8) >in.fifo &
    feeder=$!
    "$R" render - -o sig.png "${TINY[@]}" <in.fifo 2>err.txt &
    pid=$!
    for _ in $(seq 100); do
      cgt=$(awk '/^SigCgt/ {print $2}' /proc/$pid/status 2>/dev/null)
      [ -n "$cgt" ] && (( (0x$cgt & 2) != 0 )) && break
      sleep 0.02
    done
    sleep 0.2
    kill -$sig $pid
    wait $pid
    rc=$?
    want=$(case $sig in INT) echo 130 ;; TERM) echo 143 ;; KILL) echo 137 ;; esac)
    [ "$rc" = "$want" ] || fail "SIG$sig while reading the scene: exit status $rc, expected $want"
    [ $sig = KILL ] || grep -q "interrupted before rendering began; nothing was written" err.txt ||
      fail "SIG$sig while reading the scene: the message: $(cat err.txt)"
    kill $feeder 2>/dev/null
    wait $feeder 2>/dev/null
    rm -f in.fifo err.txt
    [ -z "$(ls -A)" ] || fail "SIG$sig while reading the scene left files: $(ls -A)"
  done
  ;;
shared_directory_two_hosts)
  # One directory written by two "hosts" at once (another host name and PID namespace, as a
  # container or another machine of a farm is): a render here, which cleans stale temporaries,
  # never removes the other's, whose process this host cannot see. Both finish.
  if ! unshare --pid --fork --uts --mount-proc true 2>/dev/null; then
    echo "skipped: making PID and host namespaces needs root"
    exit 0
  fi
  if [ -n "${RM_SLOW_BUILD:-}" ]; then
    # The other's temporary lives while its image is written: in the sanitizer build a render
    # long enough to catch that takes minutes (the release build runs this case).
    echo "skipped in the slow build"
    exit 0
  fi
  mkdir D
  SIZE=700  # a few seconds of rendering, and a write long enough to be seen
  RAYMARCH_NO_TMPFILE=1 unshare --pid --fork --uts --mount-proc sh -c \
    'hostname other-host; exec "$0" render "$1" -q --width "$2" --height "$2" --spp 4 --threads 1 -o D/theirs.exr' \
    "$R" "$SCENE" "$SIZE" &
  theirs=$!
  for _ in $(seq 1 400); do
    ls -a D | grep -q '^\.raymarch-other-host-' && break
    sleep 0.05
  done
  ls -a D | grep -q '^\.raymarch-other-host-' || fail "the other host's temporary never appeared: $(ls -a D)"
  RAYMARCH_NO_TMPFILE=1 expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o D/ours.png
  ls -a D | grep -q '^\.raymarch-other-host-' || [ -s D/theirs.exr ] ||
    fail "our render removed the other host's temporary"
  wait $theirs || fail "the other host's render failed"
  [ -s D/theirs.exr ] && [ -s D/ours.png ] || fail "an output is missing: $(ls -a D)"
  no_temporaries D
  ;;
same_output_twice)
  # Two renders writing the same file at once: each ends well, and the file is one whole image,
  # the one or the other, never a mix; no temporary is left.
  S=(--width 200 --height 200 --spp 2 --threads 1 -q)
  [ -z "${RM_SLOW_BUILD:-}" ] || S=(--width 48 --height 48 --spp 1 --threads 1 -q)
  "$R" render "$SCENE" "${S[@]}" -o a.png --seed 1
  "$R" render "$SCENE" "${S[@]}" -o b.png --seed 2
  for round in 1 2 3; do
    "$R" render "$SCENE" "${S[@]}" -o same.png --seed 1 &
    p1=$!
    "$R" render "$SCENE" "${S[@]}" -o same.png --seed 2 &
    p2=$!
    wait $p1 || fail "round $round: the first render failed"
    wait $p2 || fail "round $round: the second render failed"
    cmp -s same.png a.png || cmp -s same.png b.png || fail "round $round: the file is neither image"
    no_temporaries .
  done
  ;;
memory)
  expect 5 "a 8192 x 8192 image needs about 4\.[0-9] GiB of memory .* but 1\.0 GiB is the --max-memory limit" \
    "$R" render "$SCENE" -q --width 8192 --height 8192 -o big.png --max-memory 1G
  # The figure is the sum of the parts it names; a limit below what the program itself needs is
  # not helped by a smaller image.
  expect 5 "a 40 x 40 image needs about 65\.1 MiB of memory \(100 KiB for the film at 64 bytes a pixel, 1\.0 MiB to write the image, about 64\.0 MiB for the program\), but 1 KiB is the --max-memory limit; give --max-memory more than the program needs" \
    "$R" render "$SCENE" -q --width 40 --height 40 -o small.png --max-memory 1K
  expect 2 "expected a size such as 8G" "$R" render "$SCENE" "${TINY[@]}" -o x.png --max-memory lots
  [ ! -e big.png ] || fail "an image was written"
  ;;
commands)
  expect 2 "^raymarch: unknown command 'frobnicate'; the commands are render, validate, import, mesh, explore, bench and info" "$R" frobnicate
  expect 2 "^raymarch: no command given" "$R"
  # A mistyped command or option: the nearest one is suggested.
  expect 2 "^raymarch: unknown command 'rendr' \(did you mean 'render'\?\)" "$R" rendr
  expect 2 "not expected: --widht \(did you mean '--width'\?\)" "$R" render --widht 3
  expect_text 0 "render .*validate .*bench .*raymarch render --help.*Exit status: 0 success; 1 invalid scene" "$R" --help
  expect 2 "^raymarch: .*--bit-depth" "$R" render --bit-depth 12
  expect 3 "cannot write '.png': the name '.png' has no extension" "$R" render "$SCENE" "${TINY[@]}" -o .png
  # Every command's help fits a 100-column terminal, and names its values' types (no CLI11 TEXT).
  for c in "" render validate bench "bench scaling" info; do
    # shellcheck disable=SC2086  # $c is the words of a command
    wide=$("$R" $c --help | awk 'length($0) > 100' | head -3)
    [ -z "$wide" ] || fail "'raymarch $c --help' has lines wider than 100 columns: $wide"
    # shellcheck disable=SC2086
    ! "$R" $c --help | grep -E " (TEXT|INT|UINT)( |:|=|$)" || fail "'raymarch $c --help' names a type TEXT/INT"
  done
  # The default backend is auto (the GPU where there is one, else the CPU), as the docs say: the
  # help shows it, and a render without --backend runs on what 'info' says auto picks here.
  "$R" render --help | grep -q -- "--backend [A-Z]*.*=auto$" || fail "render --help: the default backend is not auto"
  auto=$("$R" info | sed -n 's/^  auto *-> \([a-z-]*\) .*/\1/p')
  [ -n "$auto" ] || fail "info does not say what auto picks: $("$R" info)"
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o d.png --stats-json d.json
  [ "$(json d.json backend)" = "$auto" ] || fail "a render without --backend ran on $(json d.json backend), not $auto"
  # bench scaling shows each run as it ends, then the median.
  expect_text 0 "dynamic +1 threads +16 x 16 +runs: \(warm-up [0-9.e-]+ s\) [0-9.e-]+; median [0-9.]+ s" \
    "$R" bench scaling --width 16 --height 16 --threads-max 1 --repeat 1 --strategies dynamic
  # --threads 0 is all cores, as threads=0 is in Python.
  expect 0 "" "$R" render "$SCENE" --width 16 --height 16 --spp 1 -q --threads 0 -o t.png --stats-json t.json
  [ "$(json t.json threads)" = "$(nproc)" ] || fail "--threads 0 rendered on $(json t.json threads) threads, not $(nproc)"
  # Without CUDA, info names the reason: switched off when it was configured, no GPU, or no nvcc.
  if [ -n "${RM_CUDA_SETTING:-}" ] && [ -z "${RM_HAVE_CUDA:-}" ]; then
    want="nvcc was not found when it was configured"
    [ -n "${RM_CUDA_NO_GPU:-}" ] && want="there was no NVIDIA GPU when it was configured"
    [ "$RM_CUDA_SETTING" = OFF ] && want="it was switched off when it was configured, RAYMARCH_CUDA=OFF"
    "$R" info | grep -q "^CUDA     not built: .*$want" || fail "info does not say '$want': $("$R" info | grep CUDA)"
  fi
  ;;
timeline_axes)
  # The timeline names its rows down the left ("thread N", scale 2), marks the time in seconds
  # along the bottom axis, and has a caption and a legend under it.
  expect 0 "" "$R" render "$SCENE" --width 64 --height 64 --spp 1 --threads 2 -q -o t.png --timeline tl.png
  python3 - tl.png "$SRC/tests" <<'EOF2' || fail "the timeline's labels, axis or legend are missing"
import sys
sys.path.insert(0, sys.argv[2])
import png_text
rows = png_text.read_rgb(sys.argv[1])
height, width = len(rows), len(rows[0]) // 3
left = {png_text.read_text(rows, 4, y, 2, 12) for y in range(height)}
assert {"thread 0", "thread 1"} <= left, sorted(left)
# The row names in order, thread 0 above thread 1.
ys = {t: min(y for y in range(height) if png_text.read_text(rows, 4, y, 2, 12) == t)
      for t in ("thread 0", "thread 1")}
assert ys["thread 0"] < ys["thread 1"], ys
found = {png_text.read_text(rows, x, y, 2, 40) for x in range(width) for y in range(height - 50, height - 10, 1)}
assert any(t.endswith(" s") and t[0].isdigit() for t in found), sorted(found)[:20]
assert any(t.startswith("0.0") for t in found), sorted(found)[:20]
assert "time since the render began" in found, sorted(found)[:40]
assert "a box per task, shades alternate" in found, sorted(found)[:40]
EOF2
  ;;
exr_info_half_depth)
  # info FILE.exr lists the channels by layer with their types; --half makes the colour 16-bit;
  # --depth-sky takes a positive depth or inf, and names itself when refused.
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o full.exr --passes
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o half.exr --passes --half --depth-sky inf
  expect_text 0 "half.exr: OpenEXR, 16 x 16 pixels.*\(main layer\): A \(16-bit float\).*Z \(32-bit float\).*diffuse: diffuse.B \(16-bit float\)" \
    "$R" info half.exr
  expect_text 0 "\(main layer\): A \(32-bit float\).*raymarch.settings" "$R" info full.exr
  [ "$(stat -c %s half.exr)" -lt "$(stat -c %s full.exr)" ] || fail "--half did not make the EXR smaller"
  echo 'not an image at all' >not.exr
  expect 3 "cannot read 'not.exr' as an OpenEXR image: .*not an image file" "$R" info not.exr
  expect 2 "^raymarch: --depth-sky: expected a positive depth such as 1e10, or inf; got '-1'" \
    "$R" render "$SCENE" "${TINY[@]}" -o x.exr --depth-sky -1
  ;;
alpha)
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o a.png --alpha
  [ "$(od -An -tu1 -j25 -N1 a.png | tr -d ' ')" = 6 ] || fail "--alpha did not write an RGBA PNG"
  expect 0 "" "$R" render "$SCENE" "${TINY[@]}" -o b.png
  [ "$(od -An -tu1 -j25 -N1 b.png | tr -d ' ')" = 2 ] || fail "the default PNG is not RGB"
  ;;
validate_hostile)
  printf 'object: &a {union: [{sphere: {}}, *a]}\n' >cycle.yaml
  out=$(timeout 10 "$R" validate "$SCENE" cycle.yaml "$WIDE" 2>&1)
  rc=$?
  [ $rc = 1 ] || fail "validate of a self-referring alias: exit status $rc"
  grep -q "mandelbulb.yaml: ok" <<<"$out" && grep -q "menger.yaml: ok" <<<"$out" ||
    fail "the other files' ok lines are missing: $out"
  grep -q "cycle.yaml:1:20: error: .*nests lists and maps more than 256 levels deep (or uses a YAML alias inside" <<<"$out" || fail "no error for the cycle: $out"
  ;;
truncated_map)
  # A run-length encoded .hdr map cut short mid-scanline: validate names the file and the
  # scanline at once (a reader that waits for more bytes would run until the timeout).
  python3 -c '
import sys
row = bytes([2, 2, 0, 64]) + (bytes([64]) + bytes(range(128, 192))) * 4
sys.stdout.buffer.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 32 +X 64\n" + row * 20 + row[:99])
' >cut.hdr
  printf 'environment: {map: %s}\nobject: {sphere: {}}\n' "$WORK/cut.hdr" >cut.yaml
  out=$(timeout 20 "$R" validate cut.yaml 2>&1)
  rc=$?
  [ $rc = 1 ] || fail "validate of a scene with a truncated map: exit status $rc: $out"
  grep -q "cut.yaml:1:20: error: environment.map: environment map '.*cut.hdr': cut short at scanline 21 of 32" <<<"$out" ||
    fail "no error naming the map and the scanline: $out"
  ;;
gpu_backends)
  # raymarch info names every backend and says whether it can run here.
  expect 0 "cpu +available" "$R" info
  expect 0 "cuda-emulated +available" "$R" info
  "$R" info | grep -Eq "^  cuda +(available|unavailable)" || fail "info does not list cuda"
  # Where CUDA cannot run, asking for it is exit status 6 with the reason, and nothing is written.
  if "$R" info | grep -Eq "^  cuda +unavailable"; then
    expect 6 "the cuda backend cannot run here: " "$R" render "$SCENE" "${TINY[@]}" --backend cuda -o c.png
    expect 6 "the hybrid backend cannot run here: " "$R" render "$SCENE" "${TINY[@]}" --backend hybrid -o c.png
    [ ! -e c.png ] || fail "a render that could not start wrote its image"
    expect 0 "" "$R" render "$SCENE" "${TINY[@]}" --backend auto -o auto.png --stats-json auto.json
    [ "$(json auto.json backend)" = cpu ] || fail "--backend auto without a GPU ran $(json auto.json backend)"
  fi
  # The GPU renderer's strategies on the emulated device: the CPU's bytes, and per-sub-domain
  # times in --tile-times (64 uniform sub-domains dealt to 3 streams by default for streams).
  expect 0 "" "$R" render "$WIDE" --width 64 --height 48 --spp 1 -q -o cpu.png
  for s in streams persistent whole; do
    expect 0 "" "$R" render "$WIDE" --width 64 --height 48 --spp 1 -q --backend cuda-emulated \
      --gpu-schedule $s --gpu-streams 3 -o $s.png --tile-times $s.csv --stats-json $s.json
    cmp -s cpu.png $s.png || fail "--gpu-schedule $s drew a different image"
    [ "$(json $s.json backend)" = cuda-emulated ] || fail "stats name $(json $s.json backend)"
  done
  [ "$(($(wc -l <streams.csv) - 1))" = 64 ] || fail "streams: $(($(wc -l <streams.csv) - 1)) sub-domains, expected 64"
  [ "$(cut -d, -f11 streams.csv | tail -n +2 | sort -u | tr '\n' ' ')" = "0 1 2 " ] ||
    fail "streams: workers $(cut -d, -f11 streams.csv | tail -n +2 | sort -u | tr '\n' ' '), expected streams 0 1 2"
  [ "$(($(wc -l <whole.csv) - 1))" = 1 ] || fail "whole: more than one task"
  expect 0 "" "$R" render "$WIDE" --width 64 --height 48 --spp 1 -q --backend cuda-emulated \
    --decompose recursive --grid 4 -o r.png --tile-times r.csv
  cmp -s cpu.png r.png || fail "streams over a recursive split drew a different image"
  expect 2 "gpu-schedule" "$R" render "$SCENE" "${TINY[@]}" --backend cuda-emulated --gpu-schedule magic -o x.png
  expect 2 "gpu-streams" "$R" render "$SCENE" "${TINY[@]}" --gpu-streams 0 -o x.png
  ;;
animation_frame_is_a_still)
  # Frame 5 of tests/scenes/anim/linear.yaml is the still render with its values set by hand:
  # fov 30 -> 60, iterations 4 -> 8 (integers), intensity 1 -> 2 over 1 s at 10 fps, the camera
  # raised from z 0 to 2.
  A=$SRC/tests/scenes/anim/linear.yaml
  expect 0 "" "$R" render "$A" --frames 5 -o frame.png --threads 1 -q
  expect 0 "" "$R" render "$A" -o still.png --threads 1 -q --set camera.fov=45 \
    --set object.mandelbulb.iterations=6 --set 'lights[0].intensity=1.5' --set 'camera.position=[0, -4, 1]'
  same_pixels frame.png still.png || fail "frame 5 differs from the still with the same values"
  expect 0 "" "$R" render "$A" -o still0.png --threads 1 -q
  same_pixels frame.png still0.png && fail "frame 5 is the scene as written: the tracks did nothing"
  # The same for an orbit and a spline (frame 37 of the example), any backend, EXR too.
  O=$SRC/examples/mandelbulb_orbit.yaml
  expect 0 "" "$R" render "$O" --frames 37 -o orbit.exr --width 32 --spp 1 -q
  expect 0 "" "$R" render "$O" --frames 37 -o orbit-scalar.exr --width 32 --spp 1 -q --backend cpu-scalar
  "$R" render "$O" --frames 37 -o orbit.png --width 32 --spp 1 -q --backend cuda-emulated || fail "cuda-emulated"
  expect 0 "" "$R" render "$O" --frames 37 -o orbit-cpu.png --width 32 --spp 1 -q
  cmp -s orbit.png orbit-cpu.png || fail "frame 37 differs between cpu and cuda-emulated"
  # A still of an animated scene says what it renders.
  expect 0 "without --frames this renders the scene as written" "$R" render "$A" -o x.png --width 8
  ;;
sequence_resume)
  # An uninterrupted sequence, then one killed (SIGKILL) after some frames and started again: the
  # second run skips what was finished, leaves no temporary, and ends byte-identical.
  O=$SRC/examples/mandelbulb_orbit.yaml
  ARGS=(--frames 0-47:4 --width 120 --spp 4 --threads 1)  # about 40 ms a frame (release)
  # Under the sanitizers (-O0) a frame is some 50 times slower: smaller frames, still slow enough
  # for the kills below to land mid-sequence.
  [ -z "${RM_SLOW_BUILD:-}" ] || ARGS=(--frames 0-47:4 --width 64 --spp 1 --threads 1)
  mkdir a b
  expect 0 "" "$R" render "$O" "${ARGS[@]}" -o a/f_%03d.png -q --stats-json a/stats.jsonl
  [ "$(ls a/f_*.png | wc -l)" = 12 ] || fail "expected 12 frames in a/"
  [ "$(wc -l <a/stats.jsonl)" = 12 ] || fail "expected 12 JSON lines"
  python3 -c "
import json,sys
lines=[json.loads(l) for l in open('a/stats.jsonl')]
assert [l['frame'] for l in lines]==list(range(0,48,4)), lines
assert all(l['costs_from'] in (-2,-1) or l['costs_from']<l['frame'] for l in lines)
" || fail "per-frame JSON lines"
  "$R" render "$O" "${ARGS[@]}" -o b/f_%03d.png -q &
  pid=$!
  for _ in $(seq 1 400); do
    [ "$(ls b 2>/dev/null | grep -c '^f_')" -ge 3 ] && break
    sleep 0.05
  done
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  n=$(ls b | grep -c '^f_')
  [ "$n" -ge 1 ] && [ "$n" -lt 12 ] || fail "expected a partial sequence after the kill, got $n frames"
  no_temporaries b
  for f in b/f_*.png; do cmp -s "$f" "a/${f#b/}" || fail "$f, finished before the kill, differs"; done
  stat -c '%n %Y %i' b/f_*.png >before.txt
  expect 0 "$n of 12 frames are already rendered and are skipped" \
    "$R" render "$O" "${ARGS[@]}" -o b/f_%03d.png --progress none
  while read -r name mtime inode; do
    [ "$(stat -c '%Y %i' "$name")" = "$mtime $inode" ] || fail "$name was rendered again"
  done <before.txt
  for f in a/f_*.png; do cmp -s "$f" "b/${f#a/}" || fail "b/${f#a/} differs from the uninterrupted run"; done
  no_temporaries b
  # --overwrite renders them again, to the same bytes.
  expect 0 "" "$R" render "$O" "${ARGS[@]}" -o b/f_%03d.png -q --overwrite
  for f in a/f_*.png; do cmp -s "$f" "b/${f#a/}" || fail "--overwrite: b/${f#a/} differs"; done
  # Frames left broken (cut short, garbage, empty, another frame's image) are not taken for
  # finished: each is named and rendered again, to the uninterrupted run's bytes.
  head -c 300 a/f_008.png >b/f_008.png
  printf 'garbage' >b/f_016.png
  : >b/f_024.png
  cp a/f_000.png b/f_032.png
  expect_text 0 "frame 8's file 'b/f_008.png' is not a finished frame.*frame 16's.*frame 24's.*frame 32's file 'b/f_032.png' is not a finished frame \(it holds frame 0\)" \
    "$R" render "$O" "${ARGS[@]}" -o b/f_%03d.png --progress none
  for f in a/f_*.png; do cmp -s "$f" "b/${f#a/}" || fail "after the broken frames: b/${f#a/} differs"; done
  # SIGINT between frames: the finished frames stay, the message says how to go on.
  rm -f b/*.png
  "$R" render "$O" "${ARGS[@]}" -o b/f_%03d.png --progress none 2>int.txt &
  pid=$!
  for _ in $(seq 1 400); do
    [ "$(ls b 2>/dev/null | grep -c '^f_')" -ge 2 ] && break
    sleep 0.05
  done
  kill -INT $pid
  wait $pid
  rc=$?
  [ "$rc" = 130 ] || [ "$(ls b | grep -c '^f_')" = 12 ] || fail "SIGINT: exit status $rc"
  [ "$rc" != 130 ] || grep -q "the finished frames are in place" int.txt || fail "SIGINT message: $(cat int.txt)"
  no_temporaries b
  ;;
progressive_interrupt)
  # The path-traced mode renders rounds of samples: SIGINT after one writes the image so far.
  # Small frames: a round takes milliseconds here and about a second in the sanitizer build, and
  # the 4096 samples would take minutes. interrupt_after_round SCENE OUT LOG FIRST [--set ...]:
  # FIRST, the samples of the first round reported.
  interrupt_after_round() {
    local scene=$1 out=$2 log=$3 first=$4
    shift 4
    "$R" render "$scene" --width 96 --height 72 --spp 4096 --threads 1 --progress none "$@" \
      -o "$out" 2>"$log" &
    pid=$!
    for _ in $(seq 1 500); do
      grep -q "samples per pixel" "$log" 2>/dev/null && break
      sleep 0.05
    done
    if ! grep -q "raymarch: $first of 4096 samples per pixel" "$log"; then
      kill -9 $pid
      fail "$out: no round reported: $(cat "$log")"
    fi
    kill -INT $pid
    wait $pid
    rc=$?
    [ "$rc" = 130 ] || fail "$out: SIGINT: exit status $rc: $(cat "$log")"
    grep -Eq "interrupted after [0-9]+ of 4096 samples per pixel .*the image so far was written to '$out'" "$log" ||
      fail "$out: SIGINT message: $(cat "$log")"
    [ -s "$out" ] || fail "$out: no image written"
    no_temporaries .
  }
  P=$SRC/examples/path_traced.yaml
  interrupt_after_round "$P" p.png int.txt 1
  # Adaptive sampling's rounds likewise (target 0: every block goes on to the 4096 samples).
  interrupt_after_round "$SRC/examples/depth_of_field.yaml" d.png dint.txt 8 \
    --set render.adaptive=0
  # The rounds of both CPU renderers add up to the same image.
  expect 0 "" "$R" render "$P" --width 40 --height 30 --spp 8 -q -o a.png
  expect 0 "" "$R" render "$P" --width 40 --height 30 --spp 8 -q --backend cpu-scalar -o b.png
  cmp -s a.png b.png || fail "cpu and cpu-scalar path-traced images differ"
  ;;
frames_errors)
  O=$SRC/examples/mandelbulb_orbit.yaml
  expect 2 "frame 96 \(in '0-96'\) is past the animation's last frame, 95" "$R" render "$O" --frames 0-96 -o f%d.png
  expect 2 "the range '9-3' ends before it starts" "$R" render "$O" --frames 9-3 -o f%d.png
  expect 2 "'x' is not a frame" "$R" render "$O" --frames 1,x -o f%d.png
  expect 2 "several frames need a file name pattern with the frame number" "$R" render "$O" --frames 0-3 -o f.png
  expect 2 "is not a frame number; write %d, %4d or %04d" "$R" render "$O" --frames 0-3 -o f%s.png
  expect 2 "has no animation section" "$R" render "$SCENE" --frames 0-3 -o f%d.png
  # An empty frame list is an error, not a still written to a file named after the pattern.
  expect 2 "^raymarch: --frames: expected frames, e.g. 0-99" "$R" render "$O" --frames '' -o 'f_%02d.png'
  [ ! -e f_%02d.png ] || fail "--frames '' wrote a file named after the pattern"
  # A refused sequence leaves no directory it made behind.
  expect 3 "the directory 'p0' does not exist" "$R" render "$O" --frames 0-3 -o 'p%d/f.png'
  env PATH=/nonexistent "$R" render "$O" --frames 0-3 -o 'made/here/f%d.png' --video v.mp4 >/dev/null 2>&1
  [ ! -e 'p%d' ] && [ ! -e made ] || fail "a refused sequence left its directory: $(ls)"
  expect 2 "--video is for frame sequences; give --frames too" "$R" render "$O" -o f.png --video v.mp4
  expect 2 "a frame sequence is written to files" "$R" render "$O" --frames 0-3 -o -
  expect 3 "expected a file ending in .mp4, .webm or .gif" "$R" render "$O" --frames 0-3 -o f%d.png --video v.avi
  expect 3 "videos are encoded by ffmpeg, which is not installed \(on Debian: sudo apt-get install ffmpeg\)" \
    env PATH=/nonexistent "$R" render "$O" --frames 0-3 -o f%d.png --video v.mp4
  RAYMARCH_FFMPEG=/nonexistent expect 3 "RAYMARCH_FFMPEG is '/nonexistent', which is not an executable file" \
    "$R" render "$O" --frames 0-3 -o f%d.png --video v.mp4
  # An ffmpeg that stops reading (or writes nothing) and exits 0 is a failure, not a video.
  printf '#!/bin/sh\nhead -c 10 >/dev/null\nexit 0\n' >quitter && chmod +x quitter
  RAYMARCH_FFMPEG=$PWD/quitter expect 3 "ffmpeg (stopped reading after [0-9]+ of 4 frames|exited with status 0 but wrote nothing)" \
    "$R" render "$O" --frames 0-3 --width 16 --spp 1 -q -o q%d.png --video q.mp4
  [ ! -e q.mp4 ] || fail "a video was left by an ffmpeg that stopped early"
  expect 3 "cannot write 'f2.png' \(--contact-sheet\): it is frame 2's file" \
    "$R" render "$O" --frames 0-3 -o f%d.png --contact-sheet f2.png
  # One frame to a plain name is rendered every time (nothing to resume), also over an old file.
  expect 0 "" "$R" render "$O" --frames 3 -o one.png --width 16 -q
  cp one.png three.png
  expect 0 "" "$R" render "$O" --frames 4 -o one.png --width 16 -q
  cmp -s one.png three.png && fail "--frames 4 -o one.png kept frame 3's file"
  # A value out of range at some frame is found before anything renders.
  cat >bad.yaml <<'EOF2'
camera: {position: [0, -4, 0], target: [0, 0, 0]}
object: {sphere: {radius: 1}}
animation:
  frames: 10
  tracks:
    - {key: camera.fov, keys: {0: 90, 9: 200}}
EOF2
  expect 1 "animation track 'camera.fov' \(bad.yaml:6:7\) at frame 8: error: camera.fov: expected a number greater than 0 and at most 179" \
    "$R" render bad.yaml --frames all -o f%d.png
  [ -z "$(ls | grep '^f')" ] || fail "frames were written before the error"
  ;;
video_and_contact_sheet)
  O=$SRC/examples/mandelbulb_orbit.yaml
  expect 0 "wrote sheet.png \(a contact sheet of 16 frames\)" "$R" render "$O" --frames all --preview -o sheet.png --width 48
  python3 -c "
import struct
d=open('sheet.png','rb').read(); w,h=struct.unpack('>II',d[16:24])
assert (w,h)==(4*48+5*4,4*48+5*4),(w,h)" || fail "contact sheet size"
  # Each thumbnail carries its frame number (0, 6, 12, ... 90: every 6th of 96) in its bottom-left
  # corner (at scale 1 on 48-pixel thumbnails, in a 9-pixel box), read back here.
  for slot in $(seq 0 15); do
    x=$((4 + slot % 4 * 52 + 1)) y=$((4 + slot / 4 * 52 + 48 - 9 + 1))
    got=$(python3 "$SRC/tests/png_text.py" sheet.png $x $y 1 3)
    [ "$got" = $((6 * slot)) ] || fail "contact sheet slot $slot: the frame number reads '$got', not $((6 * slot))"
  done
  # Beside a sequence: every 2nd of 6 frames, those already on disk read back.
  expect 0 "" "$R" render "$O" --frames 0-5 --width 16 --spp 1 -o g_%02d.png -q
  expect 0 "a contact sheet of 3 frames" "$R" render "$O" --frames 0-5 --width 16 --spp 1 -o g_%02d.png \
    --contact-sheet sheet2.png --contact-every 2
  [ "$(ls | grep -c '^f')" = 0 ] || fail "a contact sheet wrote frames"
  # SIGINT while the video is encoded (an ffmpeg that takes its time): the run stops at once with
  # status 130, leaves no video and keeps the frames.
  printf '#!/bin/sh\ncat >/dev/null\nsleep 20\n' >slow_ffmpeg && chmod +x slow_ffmpeg
  RAYMARCH_FFMPEG=$PWD/slow_ffmpeg "$R" render "$O" --frames 0-2 --width 16 --spp 1 -q -o s_%d.png \
    --video slow.mp4 &
  pid=$!
  for _ in $(seq 1 200); do
    pgrep -f slow_ffmpeg >/dev/null && break
    sleep 0.05
  done
  sleep 0.3
  start=$(date +%s)
  kill -INT $pid
  wait $pid
  rc=$?
  [ $rc = 130 ] || fail "SIGINT while encoding: exit status $rc"
  [ $(($(date +%s) - start)) -le 5 ] || fail "SIGINT while encoding: the run waited for ffmpeg"
  [ ! -e slow.mp4 ] || fail "SIGINT while encoding left a video"
  [ "$(ls s_*.png | wc -l)" = 3 ] || fail "SIGINT while encoding: the frames are not all there"
  pkill -f slow_ffmpeg 2>/dev/null
  no_temporaries .
  if ! command -v ffmpeg >/dev/null; then
    echo "ffmpeg is not installed: the video checks are skipped"
  else
    for v in v.mp4 v.webm v.gif; do
      # (Progress while it encodes, then the video.)
      expect_text 0 "encoding $v: 6 of 6 frames \(ffmpeg is finishing the file\) wrote $v \(6 frames at 24 frames a second\)" \
        "$R" render "$O" --frames 0-5 --width 32 --spp 1 --threads 1 -o f_%02d.png --video $v
      frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 $v)
      [ "$frames" = 6 ] || fail "$v has $frames frames, expected 6"
    done
    no_temporaries .
  fi
  ;;
progress_plain)
  # --progress plain: "Progress: N%" lines, N growing, the last 100; on stdout, or on stderr when
  # stdout carries the image (-o -) or the statistics (--stats-json -).
  plain() {  # plain FILE [at least]: FILE's lines are Progress: N%, N increasing, ending at 100
    python3 - "$1" "${2:-1}" <<'EOF2' || fail "--progress plain lines: $(cat "$1")"
import re, sys
lines = open(sys.argv[1]).read().splitlines()
ns = [int(re.fullmatch(r"Progress: ([0-9]+)%", l).group(1)) for l in lines]
assert len(ns) >= int(sys.argv[2]) and ns[-1] == 100, ns
assert all(a < b for a, b in zip(ns, ns[1:])), ns
EOF2
  }
  # A still: one thread reports after each of its 169 tiles, so there are many lines.
  "$R" render "$SCENE" --width 208 --height 208 --spp 1 --threads 1 -o p.png --progress plain \
    >out.txt 2>err.txt || fail "render --progress plain: $(cat err.txt)"
  plain out.txt 10
  grep -q "^wrote p.png$" err.txt || fail "the other messages left stderr: $(cat err.txt)"
  grep -q Progress err.txt && fail "progress lines on stderr: $(cat err.txt)"
  # The image on stdout: the lines go to stderr, the PNG is intact.
  "$R" render "$SCENE" "${TINY[@]}" -o - --progress plain >img.png 2>err.txt || fail "-o -: $(cat err.txt)"
  [ "$(head -c 8 img.png | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] || fail "-o - with --progress plain: stdout is not a PNG"
  plain err.txt
  "$R" render "$SCENE" "${TINY[@]}" -o s.png --progress plain --stats-json - >stats.json 2>err.txt ||
    fail "--stats-json -: $(cat err.txt)"
  python3 -c "import json; json.load(open('stats.json'))" || fail "--stats-json - with --progress plain is not JSON"
  plain err.txt
  # A sequence: the percentage of the whole sequence; rounds of a path-traced still.
  "$R" render "$SRC/examples/mandelbulb_orbit.yaml" --frames 0-3 --width 32 --spp 1 --threads 1 \
    -o f_%d.png --progress plain >seq.txt 2>err.txt || fail "sequence: $(cat err.txt)"
  plain seq.txt 4
  [ "$(grep -c '^wrote f_' err.txt)" = 4 ] || fail "sequence messages: $(cat err.txt)"
  "$R" render "$SRC/examples/path_traced.yaml" --width 40 --height 30 --spp 8 --threads 1 \
    -o pt.png --progress plain >pt.txt 2>err.txt || fail "path traced: $(cat err.txt)"
  plain pt.txt 4
  # The program never reads standard input (but for the scene '-'): with one that stays open and
  # silent, renders finish.
  exec 3< <(sleep 30)
  sleeper=$!
  timeout 20 "$R" render "$SCENE" "${TINY[@]}" -o quiet.png --progress plain <&3 >/dev/null ||
    fail "a still with an open, silent standard input did not finish"
  timeout 20 "$R" render "$SRC/examples/mandelbulb_orbit.yaml" --frames 0-1 "${TINY[@]}" \
    -o g_%d.png --progress plain <&3 >/dev/null || fail "a sequence with an open, silent standard input did not finish"
  kill $sleeper 2>/dev/null
  exec 3<&-
  expect 2 "progress" "$R" render "$SCENE" "${TINY[@]}" -o x.png --progress percent
  ;;
slurm_array)
  # examples/slurm/render-array.sbatch run as Slurm runs an array task (bash, with
  # SLURM_ARRAY_TASK_ID and SLURM_CPUS_PER_TASK set) at a tiny size: each task writes exactly its
  # chunk's frames. docs/cluster.md shows the same script.
  unset SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_MIN
  SB=$SRC/examples/slurm/render-array.sbatch
  O=$SRC/examples/mandelbulb_orbit.yaml
  K=$(grep -o -- '--frames chunk:[0-9]*' "$SB" | cut -d: -f2)
  LAST=$(sed -n 's/^#SBATCH --array=0-\([0-9]*\)$/\1/p' "$SB")
  F=$(sed -n 's/^  frames: \([0-9]*\)$/\1/p' "$O")
  [ -n "$K" ] && [ -n "$LAST" ] && [ -n "$F" ] ||
    fail "cannot read chunk:K and --array=0-N from the script, or the scene's frames ($K, $LAST, $F)"
  # The array covers the animation, and its last task has frames to render.
  [ $((LAST * K)) -lt "$F" ] && [ $(((LAST + 1) * K)) -ge "$F" ] ||
    fail "--array=0-$LAST with chunk:$K does not fit the animation's $F frames"
  while IFS= read -r line; do
    [ -z "$line" ] || grep -qxF -- "$line" "$SRC/docs/cluster.md" ||
      fail "docs/cluster.md lacks this line of the script: $line"
  done <"$SB"
  task() {  # task ID [VAR=VALUE ...]: the script as array task ID, its output in task-ID.log
    local id=$1
    shift
    env SLURM_ARRAY_TASK_ID="$id" SLURM_CPUS_PER_TASK=1 RAYMARCH="$R" SCENE="$O" "$@" \
      bash "$SB" --width 16 --spp 1 >"task-$id.log" 2>&1
  }
  names() { for f in "$@"; do printf 'orbit_%04d.png\n' "$f"; done; }
  task 1 || fail "task 1: $(cat task-1.log)"
  [ "$(ls frames)" = "$(names $(seq "$K" $((2 * K - 1))))" ] || fail "task 1 wrote: $(ls frames)"
  grep -q "^raymarch: --frames chunk:$K: chunk 1 of chunks 0-$LAST (SLURM_ARRAY_TASK_ID 1): frames $K-$((2 * K - 1))$" task-1.log ||
    fail "task 1 does not say its chunk: $(cat task-1.log)"
  [ "$(grep '^Progress: ' task-1.log | tail -1)" = "Progress: 100%" ] || fail "task 1's progress: $(cat task-1.log)"
  task "$LAST" || fail "task $LAST: $(cat task-$LAST.log)"
  [ "$(ls frames)" = "$(names $(seq "$K" $((2 * K - 1))) $(seq $((LAST * K)) $((F - 1))))" ] ||
    fail "after tasks 1 and $LAST: $(ls frames)"
  # A task past the end renders nothing, says so, and succeeds.
  task $((LAST + 1)) || fail "task $((LAST + 1)): $(cat task-$((LAST + 1)).log)"
  grep -q "past its end; nothing to render" task-$((LAST + 1)).log || fail "task past the end: $(cat task-$((LAST + 1)).log)"
  [ "$(ls frames | wc -l)" = $((K + F - LAST * K)) ] || fail "the task past the end wrote: $(ls frames)"
  # Task 1 again: its frames are there, nothing is rendered.
  task 1 || fail "task 1 again: $(cat task-1.log)"
  grep -q "$K of $K frames are already rendered and are skipped" task-1.log || fail "task 1 again: $(cat task-1.log)"
  # Task IDs are chunk numbers: an array that starts at 1 leaves chunk 0 out, and says so.
  task 2 SLURM_ARRAY_TASK_MIN=1 || fail "task 2: $(cat task-2.log)"
  grep -q "no task of it renders chunk 0 (frames 0-$((K - 1)))" task-2.log || fail "SLURM_ARRAY_TASK_MIN=1: $(cat task-2.log)"
  [ -e "frames/$(names $((2 * K)))" ] && [ ! -e "frames/$(names 0)" ] || fail "task 2 wrote: $(ls frames)"
  # --chunk I instead of the environment (which it overrides).
  A=(render "$O" --frames chunk:4 --width 16 --spp 1 --threads 1 -q)
  mkdir c && expect 0 "" env SLURM_ARRAY_TASK_ID=9 "$R" "${A[@]}" --chunk 2 -o c/f_%02d.png
  [ "$(ls c | tr '\n' ' ')" = "f_08.png f_09.png f_10.png f_11.png " ] || fail "--chunk 2 of chunk:4 wrote: $(ls c)"
  expect 0 "chunk 24 \(--chunk 24\): the animation's $F frames make 24 chunks \(0-23\), so this chunk is past its end; nothing to render" \
    "$R" render "$O" --frames chunk:4 --chunk 24 -o c/f_%02d.png
  # Mistakes name the option or the variable.
  expect 2 "^raymarch: --frames chunk:4: SLURM_ARRAY_TASK_ID is not set" "$R" "${A[@]}" -o c/f_%02d.png
  expect 2 "^raymarch: --frames chunk:4: SLURM_ARRAY_TASK_ID is 'x1', not a chunk number" \
    env SLURM_ARRAY_TASK_ID=x1 "$R" "${A[@]}" -o c/f_%02d.png
  expect 2 "^raymarch: --frames chunk:abc: expected chunk:K, K the number of frames of a chunk" \
    "$R" render "$O" --frames chunk:abc --chunk 0 -o c/f_%02d.png
  expect 2 "^raymarch: --chunk -1: expected a chunk number" "$R" "${A[@]}" --chunk=-1 -o c/f_%02d.png
  expect 2 "^raymarch: --chunk 1 is for --frames chunk:K" "$R" render "$O" --frames 0-3 --chunk 1 -o c/f_%02d.png
  expect 2 "^raymarch: --chunk is for frame sequences" "$R" render "$O" --chunk 1 -o c/f.png
  expect 2 "^raymarch: -o c/f.png: --frames chunk:4 needs a file name pattern with the frame number" \
    "$R" "${A[@]}" --chunk 0 -o c/f.png
  [ "$(ls c | wc -l)" = 4 ] || fail "a refused chunk wrote files: $(ls c)"
  ;;
explore_options)
  # The explorer's mistakes are found before it serves: the scene, the root, the backend.
  expect_text 0 "--port.*--listen.*--root.*--backend.*--open" "$R" explore --help
  expect 1 "missing.yaml.*cannot open the scene file" "$R" explore missing.yaml
  printf 'camera: {fov: 500}\n' > bad.yaml
  expect 1 "bad.yaml:1:15: error: camera.fov" "$R" explore bad.yaml
  expect 2 "--root 'no-such-folder' is not a folder" "$R" explore --root no-such-folder
  mkdir -p inside && cp "$SCENE" inside/s.yaml
  expect 2 "the scene 'inside/s.yaml' is outside --root" "$R" explore inside/s.yaml --root /usr
  expect 2 "backend" "$R" explore --backend none
  # Listening wider than this machine warns; Ctrl-C (SIGINT) stops it, exit status 0.
  "$R" explore inside/s.yaml --port 0 --listen 0.0.0.0 >out.txt 2>err.txt &
  pid=$!
  for _ in $(seq 50); do grep -q "open http" out.txt && break; sleep 0.1; done
  grep -q "^raymarch explore: open http://127.0.0.1:[0-9]*/?token=[0-9a-f]\{32\}$" out.txt ||
    fail "no address: $(cat out.txt err.txt)"
  grep -q "warning: listening on 0.0.0.0" err.txt || fail "no warning: $(cat err.txt)"
  kill -INT $pid
  wait $pid || fail "SIGINT: exit status $?: $(cat err.txt)"
  grep -q "stopped" err.txt || fail "no stop message: $(cat err.txt)"
  ;;
mandelbulber_files)
  # A Mandelbulber settings file: render and validate read it, import writes its scene file;
  # what it leaves out is a note, an error with --strict; a bad file names its line and column.
  cat >box.fract <<'FRACT'
# Mandelbulber settings file
# version 2.20
# only modified parameters
[main_parameters]
camera 3 -6 2;
target 0 0 0;
formula_1 8;
image_width 24;
image_height 16;
volumetric_fog_enabled true;
[fractal_1]
mandelbox_scale -1,5;
FRACT
  expect 0 "box.fract:10: volumetric_fog_enabled: left out" "$R" validate box.fract
  expect 0 "box.fract: ok" "$R" validate box.fract
  expect 1 "box.fract.*--strict: .* left out or approximated" "$R" validate --strict box.fract
  expect 0 "" "$R" render box.fract -o box.png --threads 1 -q
  [ -s box.png ] || fail "no image"
  expect 1 "--strict" "$R" render box.fract --strict -o strict.png --threads 1 -q
  [ ! -e strict.png ] || fail "--strict wrote an image"
  expect 0 "wrote box.yaml" "$R" import box.fract -o box.yaml
  grep -q "mandelbox: {scale: -1.5," box.yaml || fail "no Mandelbox step: $(cat box.yaml)"
  grep -q "^#   box.fract:10: volumetric_fog_enabled" box.yaml || fail "no notes in the file"
  "$R" render box.yaml -o from_yaml.png --threads 1 -q || fail "the imported scene does not render"
  same_pixels box.png from_yaml.png || fail "the .fract and its import render differently"
  expect 0 "fractal:  # formula_1: mandelbox \(8\)" "$R" import box.fract
  expect 2 "is the settings file itself" "$R" import box.fract -o box.fract
  grep -q "^formula_1 8;" box.fract || fail "the settings file was touched"
  sed 's/formula_1 8;/formula_1 999;/' box.fract >unknown.fract
  expect 1 "unknown.fract:7:11: .*formula_1: Mandelbulber's formula 999" "$R" validate unknown.fract
  sed 's/image_width 24;/image_width 2x4;/' box.fract >bad.fract
  expect 1 "bad.fract:8:13: .*image_width: expected a number" "$R" render bad.fract -o bad.png -q
  [ ! -e bad.png ] || fail "a bad file wrote an image"
  printf 'not a settings file\n' >plain.fract
  expect 1 "plain.fract:1:1: .*Mandelbulber settings file" "$R" import plain.fract
  ;;
mesh_command)
  # raymarch mesh: the formats by extension, a closed mesh (checked by the writers' own counts:
  # binary STL is 84 + 50 bytes a triangle), an unbounded scene needs --bounds, nothing written
  # on an error, a bad option named.
  expect 0 "wrote a.stl \(STL\): [0-9]+ triangles" "$R" mesh "$SRC/examples/csg.yaml" -o a.stl -r 32
  tri=$("$R" mesh "$SRC/examples/csg.yaml" -o b.stl -r 32 2>&1 | sed -E 's/.*: ([0-9]+) triangles.*/\1/')
  [ "$(stat -c %s b.stl)" = "$((84 + 50 * tri))" ] || fail "b.stl is not 84 + 50 x $tri bytes"
  for f in ply obj glb 3mf; do
    expect 0 "wrote c.$f" "$R" mesh "$SRC/examples/menger.yaml" -o "c.$f" -r 24 --colors
  done
  expect 2 "use .stl, .ply, .obj, .glb or .3mf" "$R" mesh "$SCENE" -o a.png
  printf 'object:\n  plane: {}\n' >plane.yaml
  expect 0 "note: nothing in the scene is bounded; meshing the box the camera looks at" \
    "$R" mesh plane.yaml -o p.stl -r 16
  expect 0 "wrote p.stl" "$R" mesh plane.yaml -o p.stl --bounds -1,-1,-1,1,1,1 -r 16
  echo keep >k.stl
  expect 1 "the mesh is empty" "$R" mesh "$SCENE" -o k.stl --bounds 5,5,5,6,6,6 -r 8
  [ "$(cat k.stl)" = keep ] || fail "an empty mesh replaced k.stl"
  expect 2 "--bounds 1,2,3: expected six numbers" "$R" mesh "$SCENE" -o d.stl --bounds 1,2,3
  expect 2 "--voxel -1: expected a size above 0" "$R" mesh "$SCENE" -o d.stl --voxel -1
  expect 2 "output 'plane.yaml' is the scene file itself|extension picks" "$R" mesh plane.yaml -o plane.yaml
  expect 1 "nosuch.yaml" "$R" mesh nosuch.yaml -o d.stl
  [ ! -e d.stl ] || fail "d.stl was written"
  no_temporaries .
  ;;
*)
  fail "no such case"
  ;;
esac
echo "ok ($CASE)"
