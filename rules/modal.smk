# Tables 1, 3 and 4 and Figs. 2-3 of the paper: the mount sub-system models (Table 1) and the
# vehicle's modes with the rubber mount (Table 3, Fig. 2) and with the quasi-linear mount D (Table 4, Fig. 3).


# Table 1 with the models of the study's mounts.
TABLE1_MOUNTS = [kind for kind in ("rubber", "quasi_linear", "fluid", "approximate") if kind in MOUNTS]


if STUDIES["table1"]:

    rule table1_models:
        input:
            vehicle=VEHICLE,
            **{kind: MOUNTS[kind] for kind in TABLE1_MOUNTS},
            paper=PAPER,
        output:
            table=reported(
                "results/table1_models.csv",
                "report/table1.rst",
                THE_PAPER,
                "1. Tables",
                1,
                "Table 1",
                "mount sub-system models",
            ),
        shell:
            "{params.hydromount} table1 --vehicle {input.vehicle} "
            + " ".join(f"--mount {kind}={{input.{kind}}}" for kind in TABLE1_MOUNTS)
            + " --paper {input.paper} --out {output.table} 2> {log}"


if STUDIES["table3"]:

    rule modal_rubber:
        input:
            vehicle=VEHICLE,
            mount=RUBBER,
        output:
            table=reported(
                "results/table3_modes_rubber.csv",
                "report/table3.rst",
                THE_PAPER,
                "1. Tables",
                3,
                "Table 3",
                "modes with the rubber mount",
            ),
            shapes="results/table3_mode_shapes_rubber.csv",
        shell:
            "{params.hydromount} modal --vehicle {input.vehicle} --mount {input.mount}"
            " --out {output.table} --shapes {output.shapes} 2> {log}"


if STUDIES["table4"]:

    rule modal_quasilinear:
        input:
            vehicle=VEHICLE,
            mount=QUASI_LINEAR,
        output:
            table=reported(
                "results/table4_modes_quasilinear.csv",
                "report/table4.rst",
                THE_PAPER,
                "1. Tables",
                4,
                "Table 4",
                "modes with the quasi-linear mount D",
            ),
            shapes="results/table4_mode_shapes_quasilinear.csv",
        shell:
            "{params.hydromount} modal --vehicle {input.vehicle} --mount {input.mount}"
            " --out {output.table} --shapes {output.shapes} 2> {log}"


if STUDIES["rubber_damping"]:

    rule rubber_damping_inference:
        input:
            vehicle=VEHICLE,
            mount=RUBBER,
            paper=PAPER,
        output:
            table=reported(
                "results/rubber_damping_inference.csv",
                "report/rubber_damping.rst",
                BEYOND_THE_PAPER,
                "2. Tables",
                1,
                "b_r inferred",
                "rubber damping from Table 3",
            ),
        shell:
            "{params.hydromount} rubber-damping --vehicle {input.vehicle} --mount {input.mount}"
            " --paper {input.paper} --out {output.table} 2> {log}"


if STUDIES["table3"]:

    rule fig2_engine_bounce_mode:
        input:
            vehicle=VEHICLE,
            mount=RUBBER,
            shapes=rules.modal_rubber.output.shapes,
        output:
            **figure(
                "figures/fig2_engine_bounce_mode",
                "report/fig2.rst",
                THE_PAPER,
                2,
                "Fig. 2",
                "engine bounce mode, rubber mount",
            ),
        params:
            title=title("Fig. 2: engine bounce mode, rubber mount", "Engine bounce mode: {vehicle}, {rubber}"),
        shell:
            "{params.hydromount} modeshape-figure --vehicle {input.vehicle} --mount {input.mount}"
            " --shapes {input.shapes} --mode 'Engine bounce' --title '{params.title}'"
            " --out {output.pdf} --out {output.png} 2> {log}"


if STUDIES["table4"]:

    rule fig3_coupled_modes:
        input:
            vehicle=VEHICLE,
            mount=QUASI_LINEAR,
            shapes=rules.modal_quasilinear.output.shapes,
        output:
            **figure(
                "figures/fig3_coupled_modes",
                "report/fig3.rst",
                THE_PAPER,
                3,
                "Fig. 3",
                "coupled engine bounce modes, mount D",
            ),
        params:
            title=title(
                "Fig. 3: coupled engine bounce modes, quasi-linear hydraulic mount D", "Coupled modes: {vehicle}, {quasi_linear}"
            ),
        shell:
            "{params.hydromount} modeshape-figure --vehicle {input.vehicle} --mount {input.mount}"
            " --shapes {input.shapes} --mode 'Coupled mode I (in phase)' --mode 'Coupled mode II (out of phase)'"
            " --title '{params.title}' --out {output.pdf} --out {output.png} 2> {log}"
