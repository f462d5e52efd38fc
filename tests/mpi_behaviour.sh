#!/usr/bin/env bash
# Cluster renders under mpirun (tests/CMakeLists.txt registers each case when MPI is built):
# tests/mpi_behaviour.sh RAYMARCH SOURCE_DIR WORK_DIR CASE. Ranks run on this machine
# (--oversubscribe); each case prints what it checks and exits non-zero on the first failure.
set -u
R=$1
SRC=$2
WORK=$3/$4
CASE=$4
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
MPIRUN=(mpirun --oversubscribe)
fail() {
  echo "FAIL ($CASE): $*" >&2
  exit 1
}
SCENE=$SRC/examples/menger.yaml
# A still to r.png on two ranks in the background (its mpirun in $job, its output in LOG), once
# its checkpoint holds more than BYTES: start_still BYTES LOG RENDER-ARGS...
start_still() {
  local bytes=$1 log=$2
  shift 2
  rm -f r.png r.png.ckpt
  "${MPIRUN[@]}" -np 2 "$R" render "$@" -q -o r.png >"$log" 2>&1 &
  job=$!
  for _ in $(seq 1 500); do
    [ -f r.png.ckpt ] && [ "$(stat -c %s r.png.ckpt)" -gt "$bytes" ] && break
    sleep 0.02
  done
}
# The processes of that render of rank RANK, or of every rank: rank_pids RANK|all
rank_pids() {
  local p rank
  for p in $(pgrep -f "raymarch render .*-o r.png"); do
    rank=$(tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | sed -n 's/^OMPI_COMM_WORLD_RANK=//p')
    [ -n "$rank" ] && { [ "$1" = all ] || [ "$1" = "$rank" ]; } && echo "$p"
  done
}

case $CASE in
images)
  # 1, 2 and 3 ranks, every decomposition: the bytes of the single-process render.
  "$R" render "$SCENE" --width 96 --threads 1 -q -o single.png || fail "single-process render"
  for np in 1 2 3; do
    for d in auto uniform recursive dynamic guided; do
      "${MPIRUN[@]}" -np $np "$R" render "$SCENE" --width 96 --threads 1 -q --decompose $d \
        --grid 3 --tile 24 -o "np$np-$d.png" || fail "np $np, $d: exit status $?"
      cmp -s single.png "np$np-$d.png" || fail "np $np, $d: a different image"
    done
  done
  # The DOF example with 16 samples a pixel and a 16-bit PNG. (EXR headers name the backend,
  # mpi+cpu, so their bytes differ; the films' equality to the bit is tests/cluster_test.cpp's.)
  "$R" render "$SRC/examples/depth_of_field.yaml" --width 64 --threads 1 -q -o dof.png --bit-depth 16
  "${MPIRUN[@]}" -np 3 "$R" render "$SRC/examples/depth_of_field.yaml" --width 64 --threads 1 -q \
    -o dof-np3.png --bit-depth 16 || fail "np 3 depth of field"
  cmp -s dof.png dof-np3.png || fail "np 3: a different depth-of-field image"
  # An EXR needs the films' auxiliary fields (depth, normal, steps, iterations), which the ranks
  # send only for it: every channel the same, bit for bit.
  "$R" render "$SRC/examples/depth_of_field.yaml" --width 64 --threads 1 -q -o dof.exr
  "${MPIRUN[@]}" -np 3 "$R" render "$SRC/examples/depth_of_field.yaml" --width 64 --threads 1 -q \
    -o dof-np3.exr || fail "np 3 depth of field, EXR"
  "${RM_EXR_SAME_PIXELS:?}" dof.exr dof-np3.exr || fail "np 3: a different EXR"
  ;;
maps_and_passes)
  # A scene lit by an environment map (its texels go to each rank once) and an EXR with the
  # compositing passes: under 2 and 3 ranks, the pixels of the single-process render.
  "$R" render "$SRC/examples/studio.yaml" --width 64 --spp 2 --threads 1 -q -o studio.exr ||
    fail "single-process studio"
  "$R" render "$SRC/examples/materials.yaml" --width 64 --spp 2 --threads 1 -q --passes \
    -o passes.exr || fail "single-process passes"
  for np in 2 3; do
    "${MPIRUN[@]}" -np $np "$R" render "$SRC/examples/studio.yaml" --width 64 --spp 2 --threads 1 \
      -q -o "studio-np$np.exr" || fail "np $np: the environment-mapped scene"
    "${RM_EXR_SAME_PIXELS:?}" studio.exr "studio-np$np.exr" || fail "np $np: a different studio"
    "${MPIRUN[@]}" -np $np "$R" render "$SRC/examples/materials.yaml" --width 64 --spp 2 \
      --threads 1 -q --passes -o "passes-np$np.exr" || fail "np $np: passes"
    "${RM_EXR_SAME_PIXELS:?}" passes.exr "passes-np$np.exr" || fail "np $np: different passes"
  done
  ;;
stats)
  "${MPIRUN[@]}" -np 2 "$R" render "$SCENE" --width 96 --threads 1 -q -o s.png --tile 24 \
    --stats-json s.json --tile-times t.csv --timeline tl.png || fail "render"
  python3 - "$SRC/tests" <<'PY' || fail "stats"
import csv, json, sys
sys.path.insert(0, sys.argv[1])
import png_text
tl = png_text.read_rgb("tl.png")
names = {png_text.read_text(tl, 4, y, 2, 12) for y in range(len(tl))}
assert {"rank 0", "rank 1"} <= names, names  # the timeline's rows are the ranks
s = json.load(open("s.json"))
assert s["backend"] == "mpi+cpu", s["backend"]
ranks = s["ranks"]
assert [r["rank"] for r in ranks] == [0, 1], ranks
assert sum(r["tasks"] for r in ranks) == s["tasks"], (ranks, s["tasks"])
assert all(r["bytes_sent"] > 0 and r["messages_sent"] == r["tasks"] for r in ranks), ranks
rows = list(csv.DictReader(open("t.csv")))
assert len(rows) == s["tasks"]
assert {r["worker"] for r in rows} == {"0", "1"}, {r["worker"] for r in rows}
PY
  ;;
adaptive)
  # Adaptive sampling across ranks (without a checkpoint): the single-process PNG's bytes; with
  # the checkpoint a still keeps by default, refused before the checkpoint is written.
  DOF=$SRC/examples/depth_of_field.yaml
  A=(--width 64 --spp 32 --threads 1 -q --bit-depth 16 --set render.adaptive=0.02)
  "$R" render "$DOF" "${A[@]}" -o single.png || fail "single-process adaptive render"
  "${MPIRUN[@]}" -np 3 "$R" render "$DOF" "${A[@]}" --no-checkpoint -o np3.png ||
    fail "np 3 adaptive: exit status $?"
  cmp -s single.png np3.png || fail "np 3: a different adaptive image"
  out=$("${MPIRUN[@]}" -np 2 "$R" render "$DOF" "${A[@]}" -o ckpt.png 2>&1)
  [ $? != 0 ] || fail "adaptive with a checkpoint: no refusal"
  grep -q 'a task checkpoint cannot record or resume; render without the checkpoint' <<<"$out" ||
    fail "adaptive with a checkpoint: $out"
  [ ! -e ckpt.png ] && [ ! -e ckpt.png.ckpt ] || fail "adaptive with a checkpoint: files written"
  ;;
errors)
  # A bad scene: one message (rank 0's), exit status 1, nothing written.
  printf 'object: {sphere: {radius: -1}}\n' >bad.yaml
  out=$("${MPIRUN[@]}" -np 2 "$R" render bad.yaml -o x.png 2>&1)
  rc=$?
  [ $rc = 1 ] || fail "bad scene: exit status $rc: $out"
  [ "$(grep -c 'expected a number greater than 0' <<<"$out")" = 1 ] || fail "bad scene: $out"
  [ ! -e x.png ] || fail "bad scene: a file was written"
  # A usage mistake: once, exit status 2.
  out=$("${MPIRUN[@]}" -np 3 "$R" render "$SCENE" --frames 0-3 -o f%d.png 2>&1)
  [ $? = 2 ] || fail "--frames without an animation: $out"
  [ "$(grep -c 'has no animation section' <<<"$out")" = 1 ] || fail "--frames: $out"
  ;;
sequence)
  # An animation under mpirun, frame-parallel (whole frames dealt to ranks) and image-parallel
  # (each frame across the ranks): the files of a single-process run.
  O=$SRC/examples/mandelbulb_orbit.yaml
  F=(--frames 0-95:8 --width 48 --spp 1 --threads 1)
  "$R" render "$O" "${F[@]}" -q -o one_%02d.png || fail "single"
  out=$("${MPIRUN[@]}" -np 3 "$R" render "$O" "${F[@]}" --progress none -o frames_%02d.png \
    --stats-json frames.jsonl 2>&1) || fail "frame-parallel: $out"
  for r in 0 1 2; do grep -q "rank $r)" <<<"$out" || fail "frame-parallel: rank $r wrote no frame: $out"; done
  "${MPIRUN[@]}" -np 3 "$R" render "$O" "${F[@]}" -q --distribute tiles -o tiles_%02d.png --tile 16 \
    --stats-json tiles.jsonl || fail "image-parallel: exit status $?"
  for f in one_*.png; do
    cmp -s "$f" "frames_${f#one_}" || fail "frame-parallel: frame ${f#one_} differs"
    cmp -s "$f" "tiles_${f#one_}" || fail "image-parallel: frame ${f#one_} differs"
  done
  [ "$(wc -l <frames.jsonl)" = 12 ] && [ "$(wc -l <tiles.jsonl)" = 12 ] || fail "expected 12 JSON lines"
  grep -q '"backend": "mpi+cpu"' tiles.jsonl || fail "--distribute tiles did not render across the ranks"
  # Killed mid-sequence (SIGKILL of a worker) and run again: only the missing frames, same bytes.
  rm -f frames_*.png
  "${MPIRUN[@]}" -np 3 "$R" render "$O" --frames 0-95:4 --width 160 --spp 4 --threads 1 -q \
    -o k_%02d.png >k.txt 2>&1 &
  job=$!
  for _ in $(seq 1 400); do
    [ "$(ls | grep -c '^k_')" -ge 3 ] && break
    sleep 0.02
  done
  for p in $(pgrep -f "raymarch render .*-o k_%02d.png"); do
    tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=2" && kill -9 "$p"
  done
  wait $job
  n=$(ls | grep -c '^k_')
  [ "$n" -lt 24 ] || fail "the sequence finished before the kill"
  ls -a | grep -E '\.tmp$|^\.raymarch-' && fail "temporary files left"
  out=$("${MPIRUN[@]}" -np 3 "$R" render "$O" --frames 0-95:4 --width 160 --spp 4 --threads 1 \
    --progress none -o k_%02d.png 2>&1) || fail "the second run: $out"
  grep -q "$n of 24 frames are already rendered and are skipped" <<<"$out" || fail "resume: $out"
  "$R" render "$O" --frames 0-95:4 --width 160 --spp 4 --threads 1 -q -o ref_%02d.png
  for f in ref_*.png; do cmp -s "$f" "k_${f#ref_}" || fail "frame ${f#ref_} differs after the resume"; done
  ;;
resume)
  # A still killed mid-render (SIGKILL of rank 0, then of a worker) and resumed: only the missing
  # tasks are rendered, and the image has the bytes of an uninterrupted run.
  S=$SRC/examples/mandelbulb.yaml
  ARGS=(--width 600 --spp 64 --threads 1 --tile 32)
  "${MPIRUN[@]}" -np 2 "$R" render "$S" "${ARGS[@]}" -q -o full.png --stats-json full.json ||
    fail "uninterrupted render"
  total=$(python3 -c "import json; print(json.load(open('full.json'))['tasks'])")
  for victim in 0 1; do
    # Once the checkpoint holds some tasks, kill the rank.
    start_still 2000000 log$victim.txt "$S" "${ARGS[@]}"
    pid=$(rank_pids $victim)
    [ -n "$pid" ] || fail "rank $victim not found (did the render finish first?)"
    kill -9 "$pid"
    wait $job
    rc=$?
    # What a user sees (docs/cluster.md): mpirun ends the job with its own status, 128 + 9.
    [ "$rc" = 137 ] || fail "rank $victim killed: mpirun's exit status $rc, documented as 137"
    [ ! -e r.png ] || fail "rank $victim killed: an image was written"
    [ -f r.png.ckpt ] || fail "rank $victim killed: no checkpoint"
    out=$("${MPIRUN[@]}" -np 2 "$R" render "$S" "${ARGS[@]}" -o r.png --resume --stats-json r.json 2>&1) ||
      fail "resume after rank $victim: $out"
    grep -q "resuming: [0-9]* of $total tasks are in 'r.png.ckpt'" <<<"$out" || fail "resume: $out"
    done_before=$(grep -o "resuming: [0-9]*" <<<"$out" | grep -o "[0-9]*")
    [ "$done_before" -gt 0 ] || fail "nothing was kept from the killed run"
    rendered=$(python3 -c "import json; print(json.load(open('r.json'))['tasks'])")
    [ "$rendered" = $((total - done_before)) ] || fail "rendered $rendered tasks, expected $((total - done_before))"
    cmp -s full.png r.png || fail "resumed after rank $victim died: a different image"
    [ ! -e r.png.ckpt ] || fail "the checkpoint was left after a finished render"
  done
  # --resume without mpirun is refused.
  out=$("$R" render "$S" --width 16 -o x.png --resume 2>&1)
  [ $? = 2 ] && grep -q "for stills rendered under mpirun" <<<"$out" || fail "--resume alone: $out"
  ;;
signals)
  # Ctrl-C or scancel (SIGINT / SIGTERM to mpirun, or to every rank), and a signal to one rank
  # alone, while the checkpoint is being written: the job ends within seconds (the other ranks
  # stop their tasks), writes no image, says where the finished tasks are, and its checkpoint is
  # sound (no torn or damaged record): --resume gives the bytes of an uninterrupted run.
  S=$SRC/examples/mandelbulb.yaml
  # Long enough that mpirun, which passes a signal on to the ranks after about 2 s, finds the
  # render still running.
  ARGS=(--width 480 --spp 64 --threads 1 --tile 32)
  "${MPIRUN[@]}" -np 2 "$R" render "$S" "${ARGS[@]}" -q -o full.png || fail "uninterrupted render"
  for how in INT:mpirun TERM:all TERM:0 TERM:1; do
    sig=${how%%:*} who=${how#*:}
    start_still 300000 log.txt "$S" "${ARGS[@]}"
    pids=$(rank_pids "$who")
    [ "$who" = mpirun ] && pids=$job
    [ -n "$pids" ] || fail "$how: no process to signal (did the render finish first?)"
    start=$(date +%s)
    # shellcheck disable=SC2086  # a list of process ids
    kill -$sig $pids
    wait $job
    rc=$?
    took=$(($(date +%s) - start))
    [ "$took" -le 10 ] || fail "$how: the job took $took s to end"
    # What a user sees (docs/cluster.md): rank 0 interrupted ends with 128 + the signal (mpirun
    # says 1 when it forwards the signal itself); a worker interrupted ends the job with status 7.
    case $who in
    mpirun | all) want="1|130|143" msg="interrupted; nothing was written; the finished tasks are in 'r.png.ckpt'" ;;
    0) want=143 msg="interrupted; nothing was written; the finished tasks are in 'r.png.ckpt'" ;;
    1) want=7 msg="rank 1 on .*: was stopped by a signal; the finished tasks are in 'r.png.ckpt'" ;;
    esac
    grep -Eqx "$want" <<<"$rc" || fail "$how: exit status $rc, expected $want: $(cat log.txt)"
    grep -q "$msg" log.txt || fail "$how: the message: $(cat log.txt)"
    [ ! -e r.png ] || fail "$how: an image was written"
    out=$("${MPIRUN[@]}" -np 2 "$R" render "$S" "${ARGS[@]}" -o r.png --resume 2>&1) || fail "$how: resume: $out"
    grep -q "resuming: [0-9]* of [0-9]* tasks are in 'r.png.ckpt'$" <<<"$out" ||
      fail "$how: the checkpoint is not sound: $out"
    cmp -s full.png r.png || fail "$how: resumed: a different image"
  done
  ;;
netns)
  # Two "hosts": network namespaces joined by a veth pair, rank 1 launched in the second through an
  # rsh agent (with a hostname of its own), MPI over TCP only, so the task films really cross a
  # network interface. Needs root (ip netns); says so and passes without it.
  h1=rm$$a h2=rm$$b
  if ! ip netns add "$h1" 2>/dev/null; then
    echo "skipped: cannot create network namespaces here (needs root and ip netns)"
    exit 0
  fi
  trap 'ip netns del "$h1" 2>/dev/null; ip netns del "$h2" 2>/dev/null' EXIT
  ip netns add "$h2" || fail "ip netns add"
  ip link add "v$h1" type veth peer name "v$h2" || fail "veth"
  ip link set "v$h1" netns "$h1" && ip link set "v$h2" netns "$h2" || fail "veth into namespaces"
  ip -n "$h1" addr add 10.77.0.1/24 dev "v$h1" && ip -n "$h2" addr add 10.77.0.2/24 dev "v$h2" ||
    fail "addresses"
  for n in "$h1" "$h2"; do ip -n "$n" link set lo up; done
  ip -n "$h1" link set "v$h1" up && ip -n "$h2" link set "v$h2" up || fail "links up"
  cat >rsh.sh <<EOF2
#!/bin/sh
host=\$1; shift
case \$host in
  10.77.0.2) exec ip netns exec $h2 unshare --uts sh -c 'hostname second-host; exec sh -c "\$0"' "\$*" ;;
  *) exec sh -c "\$*" ;;
esac
EOF2
  chmod +x rsh.sh
  printf '10.77.0.1 slots=1\n10.77.0.2 slots=1\n' >hosts
  "$R" render "$SCENE" --width 160 --threads 1 -q -o single.png || fail "single"
  before=$(ip netns exec "$h2" cat "/sys/class/net/v$h2/statistics/tx_bytes")
  timeout 120 ip netns exec "$h1" mpirun --hostfile hosts -np 2 --mca plm_rsh_agent "$PWD/rsh.sh" \
    --mca plm_rsh_no_tree_spawn 1 --mca btl self,tcp --mca btl_tcp_if_include 10.77.0.0/24 \
    --mca oob_tcp_if_include 10.77.0.0/24 "$R" render "$SCENE" --width 160 --threads 1 -q \
    --tile 32 -o two.png --stats-json two.json || fail "mpirun across namespaces: exit status $?"
  after=$(ip netns exec "$h2" cat "/sys/class/net/v$h2/statistics/tx_bytes")
  cmp -s single.png two.png || fail "a different image across the namespaces"
  python3 - "$((after - before))" <<'PY' || fail "traffic"
import json, sys
veth = int(sys.argv[1])
ranks = json.load(open("two.json"))["ranks"]
assert ranks[1]["host"] == "second-host", ranks
assert ranks[1]["tasks"] > 0 and ranks[1]["bytes_sent"] > 0, ranks
assert veth >= ranks[1]["bytes_sent"], (veth, ranks[1]["bytes_sent"])
print("rank 1 on %s sent %d bytes of task films; the veth carried %d" % (ranks[1]["host"], ranks[1]["bytes_sent"], veth))
PY
  ;;
kill_worker)
  # A worker killed (SIGKILL) mid-render ends the job, within a bounded time, with no image file.
  "${MPIRUN[@]}" -np 2 "$R" render "$SRC/examples/mandelbulb.yaml" --width 400 --spp 16 --threads 1 \
    -q -o killed.png >log.txt 2>&1 &
  job=$!
  worker=""
  for _ in $(seq 1 200); do
    for p in $(pgrep -f "raymarch render .*killed.png"); do
      if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then
        worker=$p
      fi
    done
    [ -n "$worker" ] && break
    sleep 0.05
  done
  [ -n "$worker" ] || fail "no worker process found"
  sleep 0.3
  kill -9 "$worker"
  for _ in $(seq 1 600); do
    kill -0 $job 2>/dev/null || break
    sleep 0.1
  done
  kill -0 $job 2>/dev/null && { kill -9 $job; fail "the job still runs 60 s after a worker died"; }
  wait $job
  rc=$?
  [ $rc != 0 ] || fail "exit status 0 after a worker died"
  [ ! -e killed.png ] || fail "an image was written after a worker died"
  ls -a | grep -E '\.tmp$|^\.raymarch-' && fail "temporary files left"
  ;;
*)
  fail "no such case"
  ;;
esac
echo "ok ($CASE)"
