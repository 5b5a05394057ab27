#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond pde poisson with --solver petsc on two MPI ranks: each rank computes the stencils of
# its own rows, the solution agrees with the serial UMFPACK one, rank 0 alone prints one line
# and writes --out.  Skipped (77) without mpiexec or the petsc solver.
. "$(dirname "$0")/common.sh"

kv() { awk -v k="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if (index($i, k "=") == 1) { print substr($i, length(k) + 2); exit } }' "$2"; }
close() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t * (b < 0 ? -b : b)) }'; }

if expect_ok "serial umfpack" -- "$FROND" pde poisson --domain disk --bc neumann-left --nodes 3000; then
  cp "$OUT" "$TMP/serial"
  if expect_ok "petsc on two ranks" -- mpi2 "$FROND" pde poisson --domain disk \
    --bc neumann-left --nodes 3000 --solver petsc --option petsc.rtol=1e-12 --out "$TMP/out"; then
    check "one line, from rank 0" eval 'test "$(count_lines "$OUT")" -eq 1'
    check "the same nodes ($(kv nodes "$OUT"))" eval 'test "$(kv nodes "$OUT")" = "$(kv nodes "$TMP/serial")"'
    check "ghost nodes on the Neumann side ($(kv ghosts "$OUT"))" \
      eval 'test "$(kv ghosts "$OUT")" -gt 0 && test "$(kv ghosts "$OUT")" = "$(kv ghosts "$TMP/serial")"'
    check "the same error ($(kv max_error "$OUT") against $(kv max_error "$TMP/serial"))" \
      close "$(kv max_error "$OUT")" "$(kv max_error "$TMP/serial")" 1e-6
    check "Krylov iterations reported ($(kv iterations "$OUT"))" eval 'test "$(kv iterations "$OUT")" -gt 0'
    check "rank 0 wrote nodes.txt" eval 'test "$(grep -vc "^#" "$TMP/out/nodes.txt")" -eq "$(kv nodes "$OUT")"'
  fi
fi
finish
