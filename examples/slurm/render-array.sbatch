#!/bin/bash
# An animation rendered by a Slurm job array: array task I renders chunk I of the animation,
# frames 8I to 8I+7, so the 12 tasks of --array=0-11 render the 96 frames of
# examples/mandelbulb_orbit.yaml. Submit it from the repository's directory:
#
#   sbatch examples/slurm/render-array.sbatch                # the whole animation
#   sbatch --array=3,7 examples/slurm/render-array.sbatch    # chunks 3 and 7 again
#   sbatch examples/slurm/render-array.sbatch --width 1920   # more options for raymarch
#
# For F frames in chunks of K frames, use --array=0-N with N = ceil(F / K) - 1.
#SBATCH --job-name=raymarch-orbit
#SBATCH --array=0-11
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=00:30:00
#SBATCH --output=raymarch-orbit-%A_%a.log
set -eu
RAYMARCH=${RAYMARCH:-raymarch}
SCENE=${SCENE:-examples/mandelbulb_orbit.yaml}
"$RAYMARCH" render "$SCENE" --frames chunk:8 -o frames/orbit_%04d.png \
    --threads "$SLURM_CPUS_PER_TASK" --progress plain "$@"
