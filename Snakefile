# powderbed: blade spreaders for powder bed fusion by DEM on LAMMPS (Haeri 2017).
# `snakemake --cores 2` builds every figure and table of the default config.

from snakemake.utils import min_version

from powderbed.cluster import missing_slurm_settings
from powderbed.dem.checkpoint import held_checkpoints, outside
from powderbed.prepare import prepare_config

min_version("9.0")


# the default scene, beside the Snakefile whatever --directory says;
# `--configfile X` merges X over it (config/paper.yaml and
# .test/config/config.yaml are such overlays: see config/README.md)
configfile: f"{workflow.basedir}/config/config.yaml"


report: "workflow/report/workflow.rst"


# drop an overlay's nulls, name the results root by the overlays (results/paper
# for config/paper.yaml), fill the knobs of the fidelity level the config does
# not set itself, validate against the schema (powderbed/config.schema.yaml),
# check what spans several keys
prepare_config(
    config,
    f"{workflow.basedir}/config/fidelity.yaml",
    workflow.overwrite_configfiles,
)


include: "workflow/rules/common.smk"
include: "workflow/rules/templates.smk"
include: "workflow/rules/grains.smk"
include: "workflow/rules/bed.smk"
include: "workflow/rules/spreading.smk"
include: "workflow/rules/shear.smk"
include: "workflow/rules/figures.smk"


# the speed-accuracy trade: a target of its own, for configs that define it
if "tradeoff" in config:

    include: "workflow/rules/tradeoff.smk"


# the blade contrasts against the bed's size: the same, for configs that define it
if "scene_study" in config:

    include: "workflow/rules/scene_study.smk"


# the paper's Fig. 6 claims, on the scene study's runs
if "paper_claims" in config:

    include: "workflow/rules/claims.smk"


onstart:
    # before the first job is submitted: Snakemake 9 does not pass
    # --replace-workflow-config on to the jobs a cluster executor starts, so each
    # would merge its config over config/config.yaml again and build other inputs
    if (
        workflow.executor_plugin.common_settings.non_local_exec
        and workflow.config_settings.replace_workflow_config
    ):
        raise WorkflowError(
            "--replace-workflow-config does not reach the jobs of the "
            f"{workflow.executor_plugin.name} executor: give the config as an "
            "overlay (--configfile FILE, merged over config/config.yaml) instead"
        )
    # on Slurm: a job without an account or partition would be billed to a
    # guessed account or queued in the default partition
    if workflow.executor_plugin.name == "slurm":
        problems = missing_slurm_settings(
            (job.rule.name, job.resources) for job in workflow.dag.needrun_jobs()
        )
        if problems:
            raise WorkflowError("\n".join(problems))
    # deletes nothing: a checkpoint outside this config's runs may be another
    # config's killed run (an overlay's root lies below the default's), which
    # that config resumes; a run deletes its own folder's checkpoint when its
    # key changed
    elsewhere = outside(held_checkpoints(Path(RESULTS)), live_run_folders())
    if elsewhere:
        print(
            f"kept {len(elsewhere)} checkpoint folders of runs this config does not make "
            f"({sum(h.size for h in elsewhere) / 1e6:.1f} MB); "
            "`powderbed checkpoints` lists them, `--remove` removes them"
        )


rule all:
    input:
        results("tables/spreading.parquet"),
        results("figures/fig03_profiles.png"),
        results("figures/fig06_blade_sweep.png"),
        results("figures/sweep_gallery.png"),
        results("tables/optimum.json"),
        results("tables/blade_summary.csv"),
        results("tables/readme_tables.md"),
        results("tables/cost_model.csv"),
        results("figures/fig11_roller_vs_blade.png"),
        results("figures/fig05_flow_curves.png"),
        results("tables/phi_c.json"),
        results("tables/table2_discretisation.parquet"),
        results("tables/msa_sphere_counts.parquet"),
        results("figures/fig08_discretisation.png"),
        results("figures/fig09_smoothing.png"),
        results("figures/fig10_grains.png"),
        expand(results("templates/grain_{grain}.mol"), grain=GRAINS),
        snapshots(),
