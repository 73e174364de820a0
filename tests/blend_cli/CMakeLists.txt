# `reachdb blend`, `reachdb eval --methods` and `reachdb sweep --method`, the
# real binary on a real library made by `reachdb generate`: clips written by
# each blending method, the comparison finite and sensibly ordered (the
# generator scores zero against its own ground truth), one-line errors.
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(exe $<TARGET_FILE:reachdb>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/out)

foreach(mode blend eval sweep)
  add_test(NAME blend_cli:${mode}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/blend_cli_test.sh ${mode} ${exe} ${SYSTEM_PYTHON3}
            ${CMAKE_CURRENT_SOURCE_DIR} ${work}/${mode})
  set_tests_properties(blend_cli:${mode} PROPERTIES TIMEOUT 300)
endforeach()

set(missing ${work}/missing.db)
reachdb_expect(blend_cli:bad-method 2
  "^reachdb: blending method 'idw' is unknown: valid are knn, rbf, barycentric\n$" ${exe}
  blend ${missing} --method idw --goal=-0.3,1.2,0.4 -o ${work}/never.bvh)
reachdb_expect(blend_cli:bad-extension 2
  "^reachdb: -o '.*never.txt' has extension '.txt': valid are .bvh, .fbx, .glb\n$" ${exe}
  blend ${missing} --goal=-0.3,1.2,0.4 -o ${work}/never.txt)
reachdb_expect(blend_cli:missing-library 3 "^reachdb: library '.*missing.db' does not exist\n$"
  ${exe} blend ${missing} --goal=-0.3,1.2,0.4 -o ${work}/never.bvh)
reachdb_expect(blend_cli:eval-bad-method 2
  "^reachdb: --methods 'idw' is unknown: valid are network, generator, knn, rbf, barycentric\n$"
  ${exe} eval ${missing} --methods knn,idw)
# No --model: the shipped one, or $REACHDB_MODEL, named when missing.
set(no_model env REACHDB_MODEL=${work}/absent.rdbn ${exe})
set(no_model_error "^reachdb: no model given and the default '.*absent.rdbn' is missing \\(\\$REACHDB_MODEL\\): pass --model FILE \\(reachdb train makes one\\)\n$")
reachdb_expect(blend_cli:eval-network-default-model 3 "${no_model_error}"
  ${no_model} eval ${missing} --methods network,knn)
reachdb_expect(blend_cli:eval-default-model 3 "${no_model_error}" ${no_model} eval ${missing})
reachdb_expect(blend_cli:sweep-bad-method 2
  "^reachdb: --method 'idw' is unknown: valid are network, generator, knn, rbf, barycentric\n$"
  ${exe} sweep ${work}/never.db --method idw --heights 1.75 --velocities 1.2 --goal-x=-0.3 --goal-y 1.1 --goal-z 0.4)
reachdb_expect(blend_cli:sweep-examples-not-blending 2
  "^reachdb: --examples is for --method knn, rbf or barycentric, not generator\n$"
  ${exe} sweep ${work}/never.db --method generator --examples ${missing} --heights 1.75 --velocities 1.2 --goal-x=-0.3 --goal-y 1.1 --goal-z 0.4)
reachdb_expect(blend_cli:sweep-no-examples 2
  "^reachdb: .*no_examples.db holds no right-hand ground-truth motions to blend: generate some \\(reachdb generate\\) or name a library that has them with --examples\n$"
  ${exe} sweep ${work}/no_examples.db --method knn --heights 1.75 --velocities 1.2 --goal-x=-0.3 --goal-y 1.1 --goal-z 0.4)
reachdb_expect(blend_cli:sweep-generator-no-model 2
  "^reachdb: --model is for --method network, not generator\n$"
  ${exe} sweep ${work}/never.db --method generator --model ${work}/m.rdbn --heights 1.75 --velocities 1.2 --goal-x=-0.3 --goal-y 1.1 --goal-z 0.4)
reachdb_expect(blend_cli:sweep-network-default-model 3 "${no_model_error}"
  ${no_model} sweep ${work}/never.db --heights 1.75 --velocities 1.2 --goal-x=-0.3 --goal-y 1.1 --goal-z 0.4)
