# render/: subdiv -> scene -> integrator -> film -> color. Never includes anim/.
