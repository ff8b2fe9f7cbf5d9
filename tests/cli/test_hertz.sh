#!/usr/bin/env bash
# contact.law = "hertz" end to end: md (3D and 2D) and aqs (3D, FIRE and
# L-BFGS) runs complete, their files record the law in the stored config, and
# the potential energy of the last frame is the Hertz energy of its positions
# (recomputed by check_hertz.py over all pairs), not the linear one; the
# default run's is the linear energy. A bad law name is a clean error naming
# the key.
. "$(dirname "$0")/lib.sh" "$@"
HZ="/usr/bin/python3 $CLI_DIR/check_hertz.py"
MD=(-c "$DATA/cli/small_3d.toml" --set output.snapshot_every=0 --quiet --threads 2)

expect_ok md-hertz md "${MD[@]}" --set 'contact.law="hertz"' -o hertz.h5 --summary-json hertz.json &&
  check "md hertz: the run file records the law and its energy is the Hertz one" $HZ law hertz.h5 hertz
expect_ok md-linear md "${MD[@]}" -o linear.h5 &&
  check "md default: the law is linear and so is its energy" $HZ law linear.h5 linear
expect_ok md-hertz-2d md "${MD[@]}" --set system.dimension=2 --set system.volume_fraction=0.86 \
    --set 'contact.law="hertz"' -o hertz2d.h5 &&
  check "md hertz 2D: law and energy" $HZ law hertz2d.h5 hertz
expect_ok md-hertz-minimise md "${MD[@]}" --set 'contact.law="hertz"' --set 'packing.relax="minimise"' \
    --set md.steps=20 -o hertz_min.h5 &&
  check "md hertz from a minimised start: law and energy" $HZ law hertz_min.h5 hertz

AQS=(--set system.particles=128 --set aqs.strain=0.02 --set aqs.strain_step=2e-4 --set aqs.snapshot_every=0
     --set 'contact.law="hertz"' --quiet --threads 2)
for m in fire lbfgs; do
  if expect_ok aqs-hertz-$m aqs "${AQS[@]}" --set "aqs.minimiser=\"$m\"" -o aqs_$m.h5; then
    check "aqs hertz ($m): layout and converged steps" /usr/bin/python3 "$CLI_DIR/check_aqs.py" layout aqs_$m.h5 3
    check "aqs hertz ($m): law and energy" $HZ law aqs_$m.h5 hertz
  fi
done

expect_clean_error bad-law 'contact\.law' md -o bad.h5 --threads 2 --set 'contact.law="hooke"'
finish
