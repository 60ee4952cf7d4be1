# The scene study (`snakemake scene_study_rods`, not in `all`): the same scripts
# as the rod sweep's, on beds of each of `scene_study.lengths` and `.scenes`;
# and the grain study's (`snakemake scene_study_grains`), the grain study's
# scripts on grain beds of each of `scene_study.grains.lengths` and `.scenes`.


# A bed of a mix, length and scene: the main job's rule on the scene's
# domain and bed.
use rule rainfall_bed as scene_study_bed with:
    output:
        restart=f"{STUDY_BED}/bed.restart",
        rigid=f"{STUDY_BED}/bed.restart.rigid",
        dump=f"{STUDY_BED}/bed.dump",
        summary=f"{STUDY_BED}/bed.json",
    log:
        lammps=f"{STUDY_BED}/log.lammps",
        rule=results("logs/scene_study_bed/{mix}/L{length}_{scene}_seed{seed}.log"),
    benchmark:
        results("benchmarks/scene_study_bed/{mix}/L{length}_{scene}_seed{seed}.tsv")
    resources:
        tasks=config["run"]["ranks_bed"],
        mpi=MPI_LAUNCHER,
        runtime=predicted_runtime("scene_study_bed", 720),
    params:
        domain=scene_study_scene("domain"),
        bed=scene_study_scene("bed"),


# One blade of the study on a mix's, length's and scene's bed (a dam's on the
# smooth scene's: the same pour): the main job's rule on the scene, with the
# study's blade and its frames.
use rule spread_blade as scene_study_spread with:
    input:
        restart=study_bed_file("bed.restart"),
        rigid=study_bed_file("bed.restart.rigid"),
        bed_dump=study_bed_file("bed.dump"),
        bed=study_bed_file("bed.json"),
    output:
        frames=directory(f"{STUDY_BLADE}/frames"),
        dump=f"{STUDY_BLADE}/final.dump",
        summary=f"{STUDY_BLADE}/run.json",
    log:
        lammps=f"{STUDY_BLADE}/log.lammps",
        rule=results(
            f"logs/scene_study_spread/{catalogue.below_kind('scene_study_spread')}.log"
        ),
    benchmark:
        results(
            f"benchmarks/scene_study_spread/{catalogue.below_kind('scene_study_spread')}.tsv"
        )
    resources:
        tasks=config["run"]["ranks_spreading"],
        mpi=MPI_LAUNCHER,
        runtime=predicted_runtime("scene_study_spread", 2880),
    params:
        domain=scene_study_scene("domain"),
        spreading=scene_study_scene("spreading"),
        blade=lambda w: study_blade_settings(config, w.mix),
        run=STUDY_RUN_SETTINGS,
        active_window=active_window(scene_study_scene("analysis")),


# The roller of the grain study on a length's and scene's grain bed.
use rule spread_roller as scene_study_roll with:
    input:
        restart=study_bed_file("bed.restart"),
        rigid=study_bed_file("bed.restart.rigid"),
        bed_dump=study_bed_file("bed.dump"),
        bed=study_bed_file("bed.json"),
    output:
        frames=directory(f"{STUDY_ROLLER}/frames"),
        dump=f"{STUDY_ROLLER}/final.dump",
        summary=f"{STUDY_ROLLER}/run.json",
    log:
        lammps=f"{STUDY_ROLLER}/log.lammps",
        rule=results(
            f"logs/scene_study_roll/{catalogue.below_kind('scene_study_roll')}.log"
        ),
    benchmark:
        results(
            f"benchmarks/scene_study_roll/{catalogue.below_kind('scene_study_roll')}.tsv"
        )
    resources:
        tasks=config["run"]["ranks_spreading"],
        mpi=MPI_LAUNCHER,
        runtime=predicted_runtime("scene_study_roll", 2880),
    params:
        domain=scene_study_scene("domain"),
        spreading=scene_study_scene("spreading"),
        run=STUDY_RUN_SETTINGS,
        active_window=active_window(scene_study_scene("analysis")),


# One run's measures in its scene's box, the floor slip against its bed and
# the heap on its frames.
use rule analyse_run as scene_study_analyse with:
    input:
        dump=f"{STUDY_BED}/{{run}}/final.dump",
        summary=f"{STUDY_BED}/{{run}}/run.json",
        bed=study_bed_file("bed.dump"),
        frames=f"{STUDY_BED}/{{run}}/frames",
    output:
        f"{STUDY_BED}/{{run}}/metrics.json",
    log:
        results(
            f"logs/scene_study_analyse/{catalogue.below_kind('scene_study_bed')}/{{run}}.log"
        ),
    wildcard_constraints:
        run=r"(blade|roller)/.+",
    params:
        analysis=scene_study_scene("analysis"),
        labels=lambda w: {
            "mix": w.mix,
            "bed_length": float(w.length),
            "scene": w.scene,
            "bed_scene": bed_scene(config, float(w.length), w.scene, w.mix),
            "seed": int(w.seed),
        },


rule scene_study_table:
    """Every spreader on every scene of a mix's study over its beds: the
    measures and the contrasts (the rods' blades with the straight edge, the
    grains' blade with the roller), each scene against the reference (the
    longest bed in the reference scene), with 95 % intervals, the rule for
    the default scene applied to them, each scene that spreads another's
    pours (the dam) against it, and each other V against the study's first,
    both paired by bed."""
    input:
        lambda w: scene_study_metrics(STUDY_TABLES[w.study]),
    output:
        csv=report(
            results("tables/{study}.csv"),
            caption="../report/scene_study.rst",
            category="Scene study",
        ),
        reference=report(
            results("tables/{study}_vs_reference.csv"),
            caption="../report/scene_study.rst",
            category="Scene study",
        ),
        decision=report(
            results("tables/{study}_decision.csv"),
            caption="../report/scene_study.rst",
            category="Scene study",
        ),
        same_pours=report(
            results("tables/{study}_same_pours.csv"),
            caption="../report/scene_study.rst",
            category="Scene study",
        ),
        speed=report(
            results("tables/{study}_speed.csv"),
            caption="../report/scene_study.rst",
            category="Scene study",
        ),
        runs=results("tables/{study}_runs.parquet"),
    log:
        results("logs/{study}_table.log"),
    wildcard_constraints:
        study="|".join(STUDY_TABLES),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("scene_study_table"),
        reference=lambda w: reference_scene(config, STUDY_TABLES[w.study]),
        velocity=float(config["scene_study"]["velocities"][0]),
        spreader_keys=lambda w: STUDY_KEYS[STUDY_TABLES[w.study]],
    script:
        "../scripts/scene_study_table.py"


rule scene_study_figure:
    """phi_s, the layer's solid height and the floor slip against the bed's
    length, per scene, spreader and V."""
    input:
        results("tables/{study}.csv"),
    output:
        report(
            results("figures/{study}.png"),
            caption="../report/scene_study.rst",
            category="Scene study",
        ),
    log:
        results("logs/{study}_figure.log"),
    wildcard_constraints:
        study="|".join(STUDY_TABLES),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("scene_study_figure"),
        diameter=config["material"]["sphere_diameter"],
    script:
        "../scripts/scene_study_figure.py"


rule scene_study_rods:
    """The scene study of the rods (not part of `all`)."""
    input:
        study_outputs("scene_study_rods"),


if "grains" in STUDY_MIXES:

    rule scene_study_grains:
        """The grain study's scene study (not part of `all`)."""
        input:
            study_outputs("scene_study_grains"),


rule scene_study:
    """Every scene study the config defines."""
    input:
        [
            study_outputs(name)
            for name, mix in STUDY_TABLES.items()
            if mix in STUDY_MIXES
        ],
