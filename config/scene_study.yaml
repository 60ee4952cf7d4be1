# The scene studies at issue 28's full extent, for a cluster:
#   snakemake scene_study --configfile config/scene_study.yaml --workflow-profile workflow/profiles/slurm
# An overlay on config/config.yaml, like config/paper.yaml: only the lengths
# differ. The default's rod study (24, 48 and 96 D) is what a 2-core machine
# affords; this adds the 192 D beds, so that every scene's and blade's
# answer at 96 D is compared with a longer bed's. The grain study's scene
# study (`scene_study_grains`: the paper's blade and the roller) gets a 96 D
# bed, so that its 48 D answer is compared with a longer bed's. Every scene and blade of
# the default's study runs on every length and seed: what a finished run
# already holds is not run again. Its predicted cost, run by run, is in the
# main job's results/tables/cost_model.csv (config "scene_study"), and each
# of its DEM jobs asks for the walltime the cost model gives it when
# `run.throughputs` names that job's results/tables/throughputs.json. The
# model predicts the 24 and 48 D runs to within 20 % and the 96 D runs 1.5-2.6
# times too cheap (benchmarks/study_cost.py, docs/performance.md): a job that
# runs out of walltime resumes from its checkpoint (the profile's retries).
# its runs on the default's lengths are the default's own runs (only the lists
# of lengths differ), so it writes into the default's results root and runs
# only what the default has not (powderbed.prepare.results_root)
results: results
scene_study:
  lengths: [24.0, 48.0, 96.0, 192.0]   # [D]
  grains:
    lengths: [8.0, 24.0, 48.0, 96.0]   # [D]
