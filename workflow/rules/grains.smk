rule grain_stl:
    """Segment the SEM image, build its depth map, mirror it and mesh the
    closed grain at its configured size (Fig. 7); or mesh a measured height
    map (resources/depth/) at its own scale."""
    input:
        grain_image,
    output:
        results("grains/{grain}/grain.stl"),
    log:
        results("logs/grain_stl/{grain}.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("grain_stl"),
        size=lambda wildcards: config["grains"]["sizes"][wildcards.grain],
        profile=config["grains"]["profile"],
        depth=depth_settings,
    script:
        "../scripts/grain_stl.py"


rule grain_discretisation:
    """Stair-step cells (Eq. 8-9) against Eq. 10 and the mesh's exact inertia
    (one row of Table 2)."""
    input:
        grain_stl,
    output:
        row=results("grains/{grain}/discretisation.json"),
        cells=results("grains/{grain}/cells.parquet"),
    log:
        results("logs/grain_discretisation/{grain}.log"),
    benchmark:
        results("benchmarks/grain_discretisation/{grain}.tsv")
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("grain_discretisation"),
        cells=config["grains"]["cells"],
        density=config["material"]["density"],
    script:
        "../scripts/grain_discretisation.py"


rule grain_msa:
    """Greedy multi-sphere approximation at every reported S_F, and the
    molecule file at the configured S_F."""
    input:
        grain_stl,
    output:
        molecule=results("templates/grain_{grain}.mol"),
        spheres=results("grains/{grain}/msa_spheres.parquet"),
        summary=results("grains/{grain}/msa.json"),
    log:
        results("logs/grain_msa/{grain}.log"),
    benchmark:
        results("benchmarks/grain_msa/{grain}.tsv")
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("grain_msa"),
        cells=config["grains"]["cells"],
        density=config["material"]["density"],
        smoothing=config["grains"]["smoothing"],
        report=config["grains"]["smoothing_report"],
        radii=config["grains"]["radii"],
    script:
        "../scripts/grain_msa.py"


rule grain_tables:
    """Table 2 (discretisation errors) and the MSA sphere counts of every grain."""
    input:
        rows=expand(results("grains/{grain}/discretisation.json"), grain=GRAINS),
        msa=expand(results("grains/{grain}/msa.json"), grain=GRAINS),
    output:
        table2=results("tables/table2_discretisation.parquet"),
        table2_csv=report(
            results("tables/table2_discretisation.csv"),
            caption="../report/grains.rst",
            category="Grains",
        ),
        counts=results("tables/msa_sphere_counts.parquet"),
        counts_csv=results("tables/msa_sphere_counts.csv"),
    log:
        results("logs/grain_tables.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("grain_tables"),
    script:
        "../scripts/grain_tables.py"


rule grain_figures:
    """Fig. 8 (cells of the first grain), Fig. 9 (its MSA at each reported
    S_F), Fig. 10 (every grain at the configured S_F)."""
    input:
        cells=results(f"grains/{GRAINS[0]}/cells.parquet"),
        spheres=expand(results("grains/{grain}/msa_spheres.parquet"), grain=GRAINS),
    output:
        fig08=report(
            results("figures/fig08_discretisation.png"),
            caption="../report/grains.rst",
            category="Grains",
        ),
        fig09=report(
            results("figures/fig09_smoothing.png"),
            caption="../report/grains.rst",
            category="Grains",
        ),
        fig10=report(
            results("figures/fig10_grains.png"),
            caption="../report/grains.rst",
            category="Grains",
        ),
    log:
        results("logs/grain_figures.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("grain_figures"),
        grains=GRAINS,
        smoothing=config["grains"]["smoothing"],
    script:
        "../scripts/grain_figures.py"
