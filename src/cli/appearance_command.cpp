// hairfab appearance build-db | info | estimate: hair appearance parameters
// from one flash photo (Bonneel et al. 2009; appearance/).
//   build-db HAIR [--head H] -o DB   renders the synthetic dataset of one
//                                    hairstyle (resumable: --resume)
//   info DB                          its header and how it covers the space
//   estimate PHOTO --db DB ...       the nearest rendered sample (and with
//                                    --refine a local optimisation) as JSON
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "hairfab/appearance/appearance_database.h"
#include "hairfab/appearance/appearance_estimate.h"
#include "hairfab/io/image_io.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/json.h"
#include "hairfab/util/options.h"
#include "hairfab/util/timer.h"
#include "option_flags.h"

namespace hairfab::cli {
namespace {

namespace fs = std::filesystem;

PixelRect parse_rect(const std::string& text, const std::string& flag) {
  int v[4];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4)
    throw UsageError(flag + ": expected x,y,width,height in pixels, got '" + text + "'");
  if (v[2] <= 0 || v[3] <= 0) throw UsageError(flag + ": width and height must be positive");
  return {v[0], v[1], v[2], v[3]};
}

// EXR holds linear radiance (a render); PNG and JPEG are sRGB-encoded.
PhotoEncoding photo_encoding(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr" ? PhotoEncoding::kLinear : PhotoEncoding::kSrgb;
}

// photo | best match | the estimate under another light, side by side (sRGB).
void write_picture(const PreparedPhoto& photo, const HairImage& match, const HairImage& relit,
                   const fs::path& path) {
  const int w = photo.rgb.width, h = photo.rgb.height;
  Image out(3 * w, h, 3);
  const Image* panels[3] = {&photo.rgb, &match.color, &relit.color};
  for (int k = 0; k < 3; ++k)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c)
          out.at(k * w + x, y, c) = panels[k]->at(x, y, c);
  io::write_linear_image(out, path);
}

CLI::App* add_build_db(CLI::App& parent, std::function<int()>& run) {
  struct Opts {
    std::string hair, head, output, report;
    bool resume = false, overwrite = false;
    StrandReadFlags read;
    AppearanceDatabaseOptions settings;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "build-db", "Render the appearance database of one hairstyle (Bonneel et al. sec. 4.2)");
  app->add_option("hair", o->hair, "Hairstyle (any strand format)")->required();
  o->read.add(*app);
  app->add_option("--head", o->head, "Head mesh rendered with the hair");
  app->add_option("-o,--output", o->output, "Database file (.hfdb)")->required();
  app->add_flag("--resume", o->resume,
                "Continue an interrupted build of -o (its stored options are used)");
  app->add_flag("--overwrite", o->overwrite, "Replace an existing -o");
  app->add_option("--report", o->report, "Write stage times and counts (JSON)");
  bind_option_flags(*app, o->settings);
  bind_set_flag(*app, o->settings, "appearance_db");
  app->callback([o, &run] {
    run = [o] {
      const Strands strands = o->read.read(o->hair);
      std::optional<TriMesh> head;
      if (!o->head.empty()) head = io::read_mesh(o->head);
      AppearanceDatabase db;
      if (o->resume) {
        if (!fs::exists(o->output))
          throw UsageError("--resume: " + o->output + " does not exist (nothing to resume)");
        db = read_appearance_database(o->output);
        if (appearance_fingerprint(strands) != db.hairstyle.fingerprint)
          throw UsageError("--resume: " + o->hair + " is not the hairstyle " + o->output +
                           " was started with ('" + db.hairstyle.name + "')");
        if (db.complete()) {
          say(o->output + " is complete (" + std::to_string(db.samples.size()) + " samples)");
          return 0;
        }
        say("resuming " + o->output + " at sample " + std::to_string(db.samples.size()) + " of " +
            std::to_string(db.options.samples));
      } else {
        if (fs::exists(o->output) && !o->overwrite)
          throw UsageError("-o: " + o->output +
                           " exists: --resume continues it, --overwrite replaces it");
        o->settings.validate();
        db.options = o->settings;
        db.hairstyle.name = fs::path(o->hair).stem().string();
        db.hairstyle.path = fs::absolute(o->hair).string();
        db.hairstyle.head = o->head.empty() ? "" : fs::absolute(o->head).string();
        db.hairstyle.strands = strands.num_strands();
        db.hairstyle.points = strands.num_points();
        db.hairstyle.fingerprint = appearance_fingerprint(strands);
      }
      Report report;
      AppearanceBuildCallbacks callbacks;
      callbacks.checkpoint = [&](const AppearanceDatabase& d) {
        write_appearance_database(d, o->output);
      };
      Timer total;
      build_appearance_database(db, strands, head ? &*head : nullptr, callbacks, &report);
      if (!o->report.empty()) write_json_file(to_json(report), o->report);
      say("wrote " + o->output + " (" + std::to_string(db.samples.size()) + " samples, " +
          std::to_string(int(std::lround(total.seconds()))) + " s)");
      return 0;
    };
  });
  return app;
}

CLI::App* add_info(CLI::App& parent, std::function<int()>& run) {
  auto path = std::make_shared<std::string>();
  CLI::App* app = parent.add_subcommand("info", "Print an appearance database's header and coverage");
  app->add_option("database", *path, "Database file (.hfdb)")->required();
  app->callback([path, &run] {
    run = [path] {
      const AppearanceDatabase db = read_appearance_database(*path);
      std::printf("%s: hairfab appearance database, format %d, renderer %d\n", path->c_str(),
                  db.format_version, db.renderer_version);
      std::printf("hairstyle  %s (%llu strands, %llu points)%s%s\n", db.hairstyle.name.c_str(),
                  (unsigned long long)db.hairstyle.strands, (unsigned long long)db.hairstyle.points,
                  db.hairstyle.path.empty() ? "" : ", ", db.hairstyle.path.c_str());
      if (!db.hairstyle.head.empty()) std::printf("head       %s\n", db.hairstyle.head.c_str());
      std::printf("samples    %zu of %d%s, %d configurations, %dx%d, %d spp, s = %g, seed %llu\n",
                  db.samples.size(), db.options.samples, db.complete() ? "" : " (incomplete: --resume)",
                  db.options.configurations, db.options.width, db.options.height,
                  db.options.samples_per_pixel, db.options.illumination_scale,
                  (unsigned long long)db.options.seed);
      // Coverage: each parameter's range and how many of 10 equal bins of
      // its sampling range hold a sample.
      const AppearanceRanges& r = db.options.ranges;
      struct Row { const char* name; float lo, hi; float AppearanceParams::*field; };
      const Row rows[] = {{"eumelanin_hat", 0, 1, &AppearanceParams::eumelanin_hat},
                          {"pheomelanin_hat", 0, 1, &AppearanceParams::pheomelanin_hat},
                          {"alpha_r_deg", r.lobe_min_deg, r.lobe_max_deg, &AppearanceParams::alpha_r_deg},
                          {"alpha_tt_deg", r.lobe_min_deg, r.lobe_max_deg, &AppearanceParams::alpha_tt_deg},
                          {"alpha_trt_deg", r.lobe_min_deg, r.lobe_max_deg, &AppearanceParams::alpha_trt_deg},
                          {"noise", r.noise_min, r.noise_max, &AppearanceParams::noise}};
      std::printf("%-16s %9s %9s %12s\n", "parameter", "min", "max", "bins of 10");
      for (const Row& row : rows) {
        float lo = INFINITY, hi = -INFINITY;
        bool filled[10] = {};
        for (const AppearanceSample& s : db.samples) {
          const float v = s.params.*row.field;
          lo = std::min(lo, v), hi = std::max(hi, v);
          const float t = row.hi > row.lo ? (v - row.lo) / (row.hi - row.lo) : 0.f;
          filled[std::clamp(int(t * 10), 0, 9)] = true;
        }
        std::printf("%-16s %9.4g %9.4g %9d/10\n", row.name, db.samples.empty() ? 0.f : lo,
                    db.samples.empty() ? 0.f : hi, int(std::count(filled, filled + 10, true)));
      }
      double clusters = 0;
      for (const AppearanceSample& s : db.samples) clusters += double(s.feature.size());
      std::printf("clusters   %.1f per sample (of %d)\n",
                  db.samples.empty() ? 0.0 : clusters / double(db.samples.size()),
                  db.options.feature.clusters);
      return 0;
    };
  });
  return app;
}

// What `estimate --set` reaches: photo.* (preprocessing) and refine.*.
struct EstimateSettings {
  PhotoPreprocessOptions photo;
  AppearanceRefineOptions refine;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("photo", s.photo);
    v("refine", s.refine);
  }
};

CLI::App* add_estimate(CLI::App& parent, std::function<int()>& run) {
  struct Opts {
    std::string photo, mask, mask_rect, gray_card, output, picture, hair, head;
    std::vector<std::string> databases;
    std::size_t top_k = 5;
    bool refine = false;
    EstimateSettings settings;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "estimate", "Appearance parameters of a flash photo: the nearest rendered sample (sec. 4.4)");
  app->add_option("photo", o->photo, "Flash photo of the back of the head (png, jpg, exr)")->required();
  app->add_option("--db", o->databases, "Appearance database(s) (repeatable: one per hairstyle)")
      ->required();
  app->add_option("--mask", o->mask, "Hair mask image of the photo's size (white = hair)");
  app->add_option("--mask-rect", o->mask_rect,
                  "x,y,w,h: segment the hair with GrabCut inside this rectangle");
  app->add_option("--gray-card", o->gray_card,
                  "x,y,w,h of an 18% gray card: white balance and exposure from it");
  app->add_option("-o,--output", o->output, "Estimate (JSON)")->required();
  app->add_option("--picture", o->picture, "photo | best match | estimate under a new light (PNG)");
  app->add_option("--top-k", o->top_k, "Neighbours listed")->capture_default_str();
  app->add_flag("--refine", o->refine,
                "Optimise the parameters from the nearest neighbour with the renderer in the loop");
  app->add_option("--hair", o->hair,
                  "The best database's hairstyle file, when not at its recorded path (--refine, --picture)");
  app->add_option("--head", o->head, "Its head mesh, likewise");
  bind_set_flag(*app, o->settings, "estimate");
  app->callback([o, &run] {
    run = [o] {
      if (o->mask.empty() == o->mask_rect.empty())
        throw UsageError("give the hair as --mask IMAGE or --mask-rect x,y,w,h (one of them)");
      if (o->top_k == 0) throw UsageError("--top-k must be at least 1");
      std::optional<PixelRect> mask_rect, card;
      if (!o->mask_rect.empty()) mask_rect = parse_rect(o->mask_rect, "--mask-rect");
      if (!o->gray_card.empty()) card = parse_rect(o->gray_card, "--gray-card");
      Timer total;
      std::vector<AppearanceDatabase> dbs;
      for (const std::string& path : o->databases) {
        dbs.push_back(read_appearance_database(path));
        if (!dbs.back().complete())
          log_warning("appearance: ", path, " is incomplete (", dbs.back().samples.size(), " of ",
                      dbs.back().options.samples, " samples; `build-db --resume` finishes it)");
      }
      const Image photo = io::read_image(o->photo);
      std::optional<Image> mask;
      if (!o->mask.empty()) mask = io::read_image(o->mask);
      AppearanceEstimateRequest request;
      request.photo = &photo;
      request.encoding = photo_encoding(o->photo);
      request.mask = mask ? &*mask : nullptr;
      request.mask_rect = mask_rect;
      request.gray_card = card;
      request.top_k = o->top_k;
      request.refine = o->refine;
      request.photo_options = o->settings.photo;
      request.refine_options = o->settings.refine;
      request.hairstyle = [&](const AppearanceDatabase& db) {
        return read_appearance_hairstyle(db, o->hair, o->head);
      };
      AppearanceEstimate e = estimate_appearance(dbs, request);
      const AppearanceMatch& best = e.matches.overall.front();
      const AppearanceDatabase& db = dbs[best.database];
      const AppearanceSample& sample = db.samples[best.sample];
      if (!o->picture.empty()) {
        if (!e.hairstyle) e.hairstyle = read_appearance_hairstyle(db, o->hair, o->head);
        const TriMesh* head = e.hairstyle->head ? &*e.hairstyle->head : nullptr;
        const HairImage match = render_appearance_sample(db, e.hairstyle->strands, head,
                                                         sample.configuration, sample.params);
        // The new light: the flash 30 deg above and 20 deg beside the lens.
        AppearanceConfiguration moved = appearance_configuration(db.options, sample.configuration);
        moved.flash_elevation_deg = 30.f;
        moved.flash_azimuth_deg = 20.f;
        const HairImage relit =
            render_appearance_sample(db, e.hairstyle->strands, head, moved, e.params);
        write_picture(e.photo, match, relit, o->picture);
      }
      e.report.add_stage("total", total.seconds());
      Json j = appearance_estimate_json(e, dbs, o->databases, o->hair, o->head);
      j["photo"] = o->photo;
      std::string text = j.dump(2);
      write_bytes_atomically(o->output, text + "\n");
      say("estimate: " + db.hairstyle.name + " sample " + std::to_string(best.sample) +
          ", delta " + std::to_string(best.distance) + " -> " + o->output);
      return 0;
    };
  });
  return app;
}

CLI::App* add_render(CLI::App& parent, std::function<int()>& run) {
  struct Opts {
    std::string database, output, mask, params, hair, head;
    long long sample = -1;
    int configuration = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "render", "Render a database sample (or other parameters) exactly as the database saw it");
  app->add_option("database", o->database, "Database file (.hfdb)")->required();
  app->add_option("--sample", o->sample, "The sample to render");
  app->add_option("--params", o->params,
                  "m1hat,m2hat,aR,aTT,aTRT,Ng instead of a sample (with --configuration)");
  app->add_option("--configuration", o->configuration, "The traced geometry for --params")
      ->capture_default_str();
  app->add_option("-o,--output", o->output, "Image: .exr (linear) or .png (sRGB)")->required();
  app->add_option("--mask", o->mask, "Also write the database's hair mask of the render (PNG)");
  app->add_option("--hair", o->hair, "The hairstyle, when not at its recorded path");
  app->add_option("--head", o->head, "Its head mesh, likewise");
  app->callback([o, &run] {
    run = [o] {
      const AppearanceDatabase db = read_appearance_database(o->database);
      if ((o->sample >= 0) == !o->params.empty())
        throw UsageError("give --sample N or --params (one of them)");
      AppearanceParams params;
      int configuration = o->configuration;
      if (o->sample >= 0) {
        if (std::size_t(o->sample) >= db.samples.size())
          throw UsageError("--sample: " + o->database + " has " + std::to_string(db.samples.size()) +
                           " samples");
        params = db.samples[std::size_t(o->sample)].params;
        configuration = db.samples[std::size_t(o->sample)].configuration;
      } else {
        float v[6];
        char tail = 0;
        if (std::sscanf(o->params.c_str(), "%f,%f,%f,%f,%f,%f%c", &v[0], &v[1], &v[2], &v[3], &v[4],
                        &v[5], &tail) != 6)
          throw UsageError("--params: expected m1hat,m2hat,aR,aTT,aTRT,Ng, got '" + o->params + "'");
        params = {v[0], v[1], v[2], v[3], v[4], v[5]};
        params.validate("--params");
        if (configuration < 0 || configuration >= db.options.configurations)
          throw UsageError("--configuration: " + o->database + " has configurations 0 to " +
                           std::to_string(db.options.configurations - 1));
      }
      const AppearanceHairstyleGeometry files = read_appearance_hairstyle(db, o->hair, o->head);
      const HairImage image = render_appearance_sample(
          db, files.strands, files.head ? &*files.head : nullptr, configuration, params);
      io::write_linear_image(image.color, o->output);
      if (!o->mask.empty()) io::write_image(appearance_render_mask(image), o->mask);
      say("wrote " + o->output);
      return 0;
    };
  });
  return app;
}

}  // namespace

Command make_appearance_command() {
  return {"appearance",
          "Hair appearance from one flash photo: build-db, info, estimate, render (Bonneel et al. 2009)",
          [](CLI::App& app) {
            auto run = std::make_shared<std::function<int()>>();
            add_build_db(app, *run);
            add_info(app, *run);
            add_estimate(app, *run);
            add_render(app, *run);
            app.require_subcommand(1);
            return [run] { return (*run)(); };
          }};
}

}  // namespace hairfab::cli
