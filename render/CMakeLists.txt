# render/: color -> subdiv -> scene -> integrator -> film, each layer depending only on those
# before it (OpenSubdiv-style). Never includes anim/: the executable hands it one control mesh
# per frame over a fixed topology (render/subdiv/mesh.h).
add_subdirectory(color)
add_subdirectory(subdiv)
add_subdirectory(scene)
add_subdirectory(integrator)
add_subdirectory(film)
add_subdirectory(bench)
