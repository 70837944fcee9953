// Refusing evaluation objects that a model was trained on. A model's run folder (MODELS/<model>/)
// records its data file (config.yaml `data:`) and its object split (split.yaml); a grasp or
// reconstruction file written since 2026-12-21 records each object's identity (SHA-256 of its mesh file and the scale
// applied; data/io/object_identity.h). An object whose identity is in a model's train or
// validation split is refused, wherever its file now lies; one in the test split is held out and
// allowed. For data files without identities the older rule applies: the objects may not come
// from the data file's generated primitives folder nor be byte-identical to a mesh in it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace voxgrasp::tools {

// Throws "<who>: object M is training object I (NAME) of DATA, the <model>'s <split> split (same
// SHA-256, scale S); <who> on objects never used in training" for the first such object. Prints
// a note to stderr when nothing could be checked, or when an object equals a training object at
// another scale (a different size of the same shape).
void check_not_training_objects(const std::vector<std::string>& mesh_paths, double scale, const std::string& models_dir,
                                const std::string& who);

// The objects of mesh_paths that are not a train or validation object of any model (by SHA-256
// and scale), in order; prints "<who>: skipped K of N objects, training or validation objects of
// the models: NAMES" to stderr when some were left out, then checks the rest as
// check_not_training_objects does. Throws when none is left. For benchmarks on a scan folder
// whose test split is the evaluation set.
std::vector<std::string> without_training_objects(const std::vector<std::string>& mesh_paths, double scale,
                                                  const std::string& models_dir, const std::string& who);

// The opposite selection, for in-sample diagnostics (how the planners do on objects the models
// know): the objects of mesh_paths that are a train or validation object of some model, in
// order; prints "<who>: in-sample: K of N objects are training or validation objects of the
// models, and only they are planned on; left out: NAMES" to stderr. Throws when there is none.
std::vector<std::string> only_training_objects(const std::vector<std::string>& mesh_paths, double scale,
                                               const std::string& models_dir, const std::string& who);

// For `evaluate`: the names of the objects (indices into data_path's objects) whose identity is a
// train or validation object of the model at model_path (its run folder: the model file's folder
// / kind, e.g. models/classifier/). Empty when either file records no identities.
std::vector<std::string> training_objects_among(const std::string& data_path, const std::vector<std::int64_t>& objects,
                                                const std::string& model_path, const std::string& kind);

// For `datagen grasps` proposals: 1 for each of mesh_paths (at scales[k]) that is an object of the
// train split of the classifier in models_dir (MODELS/classifier/: same SHA-256 and scale), else 0
// (validation and test objects, unknown objects). Throws "<who>: ..." when the classifier's run
// folder has no readable split.yaml or records no object identities, since nothing could then be
// told apart.
std::vector<std::uint8_t> classifier_train_objects(const std::vector<std::string>& mesh_paths,
                                                   const std::vector<double>& scales, const std::string& models_dir,
                                                   const std::string& who);

}  // namespace voxgrasp::tools
