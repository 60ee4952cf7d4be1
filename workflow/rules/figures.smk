rule fig03_profiles:
    """The head profiles of the sweep's blades (Eq. 6), one panel per (a_s, b_s)."""
    output:
        report(
            results("figures/fig03_profiles.png"),
            caption="../report/fig03.rst",
            category="Blade sweep",
        ),
    log:
        results("logs/fig03_profiles.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("fig03_profiles"),
        shapes=BLADE_RUNS.dataframe[["n_s", "a_s", "b_s"]]
        .drop_duplicates()
        .to_dict("list"),
        gap=config["spreading"]["gap"],
    script:
        "../scripts/fig03_profiles.py"


rule blade_summary:
    """Each blade of the rod sweep over its beds: every measure with 95 %
    intervals, and its objective's (analysis.objective) difference to the
    straight edge and to the best blade."""
    input:
        results("tables/spreading.parquet"),
    output:
        report(
            results("tables/blade_summary.csv"),
            caption="../report/blade_summary.rst",
            category="Blade sweep",
        ),
    log:
        results("logs/blade_summary.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("blade_summary"),
        objective=config["analysis"]["objective"],
    script:
        "../scripts/blade_summary.py"


rule readme_tables:
    """The README's result tables, as Markdown: the rod sweep's blades and the
    roller against the blade, so that the README copies a job's numbers."""
    input:
        summary=results("tables/blade_summary.csv"),
        spreading=results("tables/spreading.parquet"),
    output:
        results("tables/readme_tables.md"),
    log:
        results("logs/readme_tables.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("readme_tables"),
        objective=config["analysis"]["objective"],
    script:
        "../scripts/readme_tables.py"


rule optimum:
    """The blade of the sweep with the highest mean objective
    (analysis.objective), whether it is distinguishable from the runner-up,
    and the straight edge at its V."""
    input:
        results("tables/spreading.parquet"),
    output:
        report(
            results("tables/optimum.json"),
            caption="../report/optimum.rst",
            category="Blade sweep",
        ),
    log:
        results("logs/optimum.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("optimum"),
        objective=config["analysis"]["objective"],
    script:
        "../scripts/optimum.py"


rule fig06_blade_sweep:
    """The objective over the sweep as the paper's Fig. 6: against b_s per
    n_s, and against n_s at the optimum; the straight-edge blade for reference."""
    input:
        results("tables/spreading.parquet"),
    output:
        report(
            results("figures/fig06_blade_sweep.png"),
            caption="../report/fig06.rst",
            category="Blade sweep",
        ),
    log:
        results("logs/fig06_blade_sweep.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("fig06_blade_sweep"),
        objective=config["analysis"]["objective"],
    script:
        "../scripts/fig06_blade_sweep.py"


rule sweep_gallery:
    """The side views of every blade of the sweep on the first rod bed, a row
    per blade, so the blades can be compared by eye."""
    input:
        dumps=first_bed_blades("final.dump"),
        metrics=first_bed_blades("metrics.json"),
    output:
        report(
            results("figures/sweep_gallery.png"),
            caption="../report/gallery.rst",
            category="Blade sweep",
        ),
    log:
        results("logs/sweep_gallery.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("sweep_gallery"),
        objective=config["analysis"]["objective"],
    script:
        "../scripts/sweep_gallery.py"


rule fig11_roller_vs_blade:
    """The objective, phi_s and epsilon against V, roller and optimised
    blade, realistic grains; error bars are the spread over the replicate seeds."""
    input:
        results("tables/spreading.parquet"),
    output:
        report(
            results("figures/fig11_roller_vs_blade.png"),
            caption="../report/fig11.rst",
            category="Roller vs blade",
        ),
    log:
        results("logs/fig11_roller_vs_blade.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("fig11_roller_vs_blade"),
        objective=config["analysis"]["objective"],
    script:
        "../scripts/fig11_roller_vs_blade.py"


rule cost_model:
    """Core-hours of every run of config/paper.yaml's and config/grid.yaml's
    main job and of config/scene_study.yaml's scene study, predicted from the
    throughput this run measured."""
    input:
        spreading=results("tables/spreading.parquet"),
        flow_curves=results("tables/flow_curves.parquet"),
        rod_bed=f"{BED.format(mix='rods', seed=ROD_SEEDS[0])}/bed.json",
        grain_beds=expand(f"{BED}/bed.json", mix="grains", seed=GRAIN_SEEDS),
    output:
        table=report(
            results("tables/cost_model.csv"),
            caption="../report/cost_model.rst",
            category="Tables",
        ),
        throughputs=results("tables/throughputs.json"),
    log:
        results("logs/cost_model.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("cost_model"),
        configs=lambda wildcards: predicted_configs(),
        targets=PREDICTED_TARGETS,
    script:
        "../scripts/cost_model.py"
