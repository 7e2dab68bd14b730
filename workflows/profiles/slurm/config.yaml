# Snakemake profile: the extraction jobs go to Slurm through sbatch
# (Snakemake's own Slurm executor); the merges are local rules and run where
# snakemake runs, beside the store (docs/scale-out.md).
#   snakemake -s workflows/Snakefile --profile workflows/profiles/slurm --config archive=DIR store=STORE
slurm: true
jobs: 100                # jobs queued in Slurm at once
cores: 2                 # for the local rules (the merges and the plan)
latency-wait: 60         # seconds to wait for a job's output to appear on a shared filesystem
restart-times: 1         # a job that failed (a node lost) is submitted once more
max-jobs-per-second: 10
max-status-checks-per-second: 2
printshellcmds: true
# Each rule states threads, mem_mb and runtime (minutes) in the Snakefile;
# these apply to rules that do not.
default-resources:
  - mem_mb=1000
  - runtime=10
