#!/bin/sh
# Called by bench.liggghts through `shell` (rank 0 only): append "pid utime stime" [clock ticks]
# of the calling liggghts process to $1, so run_bench.py can report the CPU time of the timed run.
p=$PPID
while [ "$p" -gt 1 ] && [ "$(cat /proc/$p/comm)" != liggghts ]; do p=$(cut -d' ' -f4 /proc/$p/stat); done
echo "$p $(cut -d' ' -f14,15 /proc/$p/stat)" >> "$1"
